#include "sim/run_simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <stdexcept>

#include "common/cubic_hermite.h"
#include "common/input_error.h"

namespace ehtm {

namespace {

bool allFinite(const SimTK::Vector& v) {
  for (int i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

// One end of an integrator step.
struct StepEnd {
  double t{};
  SimTK::Vector y, ydot;
  void take(const SimTK::State& s) {
    t = s.getTime();
    y = s.getY();
    ydot = s.getYDot();
  }
};

// Cubic Hermite interpolation of y between two step ends.
void hermite(const StepEnd& a, const StepEnd& b, double t, SimTK::Vector& y) {
  const CubicHermite p(b.t - a.t, (t - a.t) / (b.t - a.t));
  for (int i = 0; i < y.size(); ++i) y[i] = p.value(a.y[i], a.ydot[i], b.y[i], b.ydot[i]);
}

// An integration failure: the only kind of exception that ends a run as a
// failed simulation (everything else propagates: bad input, bugs).
class IntegrationFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Runs a step of the integrator's own work; what it throws is an integration
// failure, except an input error (a configuration found unusable).
template <class F>
void integrate(F f) {
  try {
    f();
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw IntegrationFailure(e.what());
  }
}

bool sameTime(double a, double b) {
  return std::fabs(a - b) <= 1e-12 * std::max(1.0, std::fabs(a));
}

}  // namespace

SimulationStats runSimulation(const SimTK::MultibodySystem& system,
                              const SimTK::State& initial, const ScheduleClock& clock,
                              const IntegratorSettings& settings, double end_time_s,
                              double dt_out_s, const OutputCallback& out,
                              const RunHooks& hooks) {
  const auto start = std::chrono::steady_clock::now();
  SimulationStats stats;
  IntegratorSettings limited = settings;
  if (clock.maxStep() > 0) {  // the delay line's contract (ScheduleClock::limitStep)
    limited.max_step_s = settings.max_step_s > 0
                             ? std::min(settings.max_step_s, clock.maxStep())
                             : clock.maxStep();
  }
  const auto integ = makeIntegrator(system, limited);
  integ->setReturnEveryInternalStep(true);
  // Never step past a breakpoint and interpolate back: CPodes would otherwise
  // leave its advanced state beyond the breakpoint, where the new schedule
  // must start. Outputs are interpolated here, between accepted steps.
  integ->setAllowInterpolation(false);
  const double t0 = initial.getTime();
  const long n_out = static_cast<long>(std::ceil((end_time_s - t0) / dt_out_s - 1e-9));
  long k = 1;  // next output index
  const auto outputTime = [&](long i) { return std::min(t0 + i * dt_out_s, end_time_s); };
  // An output of a state the integrator holds (realized already).
  const auto emit = [&](const SimTK::State& s) {
    if (hooks.state_output) {
      hooks.state_output(s.getTime(), s.getY());
    } else {
      out(s);
    }
  };
  try {
    SimTK::State s0 = initial;
    clock.setActiveTime(s0, t0);
    integrate([&] {
      integ->initialize(s0);
      system.realize(integ->getState(), SimTK::Stage::Dynamics);
    });
    emit(integ->getState());

    SimTK::State scratch = integ->getState();  // the one copy; reused for every output
    StepEnd previous, current;
    integrate([&] { system.realize(integ->getState(), SimTK::Stage::Acceleration); });
    previous.take(integ->getState());
    SimTK::Vector y_out(previous.y.size());

    while (k <= n_out) {
      const double t_break =
          std::min(clock.nextBreakpoint(integ->getTime(), false), end_time_s);
      SimTK::Integrator::SuccessfulStepStatus status{};
      integrate([&] { status = integ->stepTo(t_break, t_break); });
      if (status == SimTK::Integrator::EndOfSimulation) {
        throw IntegrationFailure("the integrator ended the simulation early");
      }
      const SimTK::State& s = integ->getState();
      if (!allFinite(s.getY())) throw IntegrationFailure("the state is no longer finite");
      if (s.getTime() <= previous.t) continue;  // start of an interval: no step taken
      integrate([&] { system.realize(s, SimTK::Stage::Acceleration); });
      current.take(s);
      const bool at_break = sameTime(current.t, t_break) && t_break < end_time_s;
      // Outputs inside the step (and at its end unless a switch happens there).
      for (; k <= n_out; ++k) {
        const double t = outputTime(k);
        if (sameTime(t, current.t)) {
          if (at_break) break;  // shown after the switch below
          emit(s);
          continue;
        }
        if (t > current.t) break;
        hermite(previous, current, t, y_out);
        if (hooks.state_output) {
          hooks.state_output(t, y_out);
          continue;
        }
        scratch.setTime(t);
        scratch.updY() = y_out;
        clock.setActiveTime(scratch, clock.activeTime(s));
        if (hooks.sync_scratch) hooks.sync_scratch(s, scratch);
        integrate([&] { system.realize(scratch, hooks.output_stage); });
        out(scratch);
      }
      if (at_break) {
        SimTK::State& advanced = integ->updAdvancedState();
        clock.setActiveTime(advanced, t_break);
        SimTK::Stage changed = SimTK::Stage::Time;
        if (hooks.on_breakpoint)
          changed = std::min(changed, hooks.on_breakpoint(advanced, t_break));
        integrate([&] {
          integ->reinitialize(changed, false);
          system.realize(integ->getState(), SimTK::Stage::Dynamics);
        });
        if (k <= n_out && sameTime(outputTime(k), t_break)) {
          emit(integ->getState());
          ++k;
        }
        integrate([&] { system.realize(integ->getState(), SimTK::Stage::Acceleration); });
        current.take(integ->getState());
      }
      std::swap(previous, current);
    }
  } catch (const IntegrationFailure& e) {
    stats.failed = true;
    stats.failure =
        "simulation failed at t = " + formatNumber(integ->getTime()) + " s: " + e.what();
  }
  stats.simulated_time_s = integ->getTime() - t0;
  stats.steps = integ->getNumStepsTaken();
  stats.realizations = integ->getNumRealizations();
  stats.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return stats;
}

}  // namespace ehtm
