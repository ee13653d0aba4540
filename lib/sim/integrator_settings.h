#pragma once
// Which integrator a simulation uses (one of Simbody's, or the project's
// Rosenbrock-W and Dormand-Prince methods), and how tightly.

#include <Simbody.h>

#include <memory>
#include <string>

#include "common/enum_names.h"
#include "common/field_table.h"

namespace ehtm {

enum class IntegratorKind {
  kRungeKuttaMerson,    ///< "rk_merson": 4th order, error controlled
  kRungeKutta3,         ///< "rk3": 3rd order, error controlled
  kRungeKuttaFeldberg,  ///< "rk_feldberg": 4(5), error controlled
  kCPodes,              ///< "cpodes": BDF/Newton, for stiff problems
  kSemiExplicitEuler2,  ///< "semi_explicit_euler2": 1st/2nd order, error controlled
  kExplicitEuler,       ///< "explicit_euler": fixed step (fixed_step_s required)
  /// "rosenbrock_w": ROS34PW2, 3rd order, linearly implicit, error controlled
  /// (ode/rosenbrock_w.h); the project's own, driven by the run loop.
  kRosenbrockW,
  /// "dormand_prince": DOPRI5, 5(4), explicit, error controlled
  /// (ode/dormand_prince.h); the run loop's own, over a system's direct
  /// right-hand side where it has one (the arm: arm/arm_dynamics.h). The
  /// default.
  kDormandPrince,
};

struct IntegratorSettings {
  IntegratorKind kind{IntegratorKind::kDormandPrince};
  /// Relative accuracy of the error control [-]; 0: the run's default,
  /// accuracyFor(). The two defaults keep every row of the Kistemaker
  /// protocol on both arms within the documented bounds of the converged
  /// solution, 0.01 deg without delay and 0.02 deg with a 25 ms delay, with a
  /// margin of about 3: a loop that feeds back through a delay amplifies the
  /// local errors 15 to 50 times more (its phase error follows the accuracy,
  /// not the method; docs/performance.md), so it needs the tighter one.
  double accuracy{0.0};
  double max_step_s{0.0};    ///< largest step [s]; 0: no limit
  double fixed_step_s{0.0};  ///< > 0: take fixed steps of this size [s]
  /// The run's bound on work: a run that needs more steps fails (exit 3,
  /// SimulationError); a fixed step that would need more is refused up front.
  long max_steps{kDefaultMaxSteps};
  double max_wall_s{0.0};  ///< > 0: a run that takes longer fails [s of wall time]
  static constexpr long kDefaultMaxSteps = 5'000'000;
  static constexpr double kDefaultAccuracy = 2e-6;         ///< no delayed feedback
  static constexpr double kDefaultDelayedAccuracy = 5e-7;  ///< a delayed feedback

  /// The accuracy a run uses: `accuracy`, or where it is 0 the default for a
  /// system with or without an element that reads a delayed signal
  /// (ScheduleClock::delayedFeedback).
  double accuracyFor(bool delayed_feedback) const {
    if (accuracy > 0) return accuracy;
    return delayed_feedback ? kDefaultDelayedAccuracy : kDefaultAccuracy;
  }
};

/// The integrators' names in files: rk_merson, rk3, ...
const EnumNames<IntegratorKind>& integratorNames();
const char* integratorName(IntegratorKind kind);
/// The integrator block of every protocol, one table: name, accuracy,
/// max_step_s, fixed_step_s.
const FieldTable<IntegratorSettings>& integratorTable();
/// InputError naming `context` for values out of range (the table's checks,
/// and explicit_euler's need of a fixed step).
void validate(const IntegratorSettings& settings, const std::string& context);

std::unique_ptr<SimTK::Integrator> makeIntegrator(const SimTK::System& system,
                                                  const IntegratorSettings& settings);

}  // namespace ehtm
