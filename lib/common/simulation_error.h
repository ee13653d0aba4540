#pragma once
// A simulation that failed part way (the integrator gave up, the state left
// the finite numbers): when, and why. Whatever was written up to then is
// kept. Distinct from InputError (bad input, found before anything runs) and
// from programming errors, which propagate as they are.

#include <stdexcept>
#include <string>

namespace ehtm {

class SimulationError : public std::runtime_error {
 public:
  explicit SimulationError(const std::string& message, double time_s = -1)
      : std::runtime_error(message), time_s_(time_s) {}
  /// When it failed [s]; < 0 if not a time in a run.
  double time_s() const { return time_s_; }

 private:
  double time_s_;
};

}  // namespace ehtm
