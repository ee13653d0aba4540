#pragma once
// What the project's one-step integration methods share (ode/rosenbrock_w.h,
// ode/dormand_prince.h): the right-hand side they integrate, their options,
// their counts, their failure, and the choice of each step's length. Pure
// maths (Eigen, no Simbody): the run loop (sim/run_simulation.cpp) drives
// them over a system's realizations or its direct right-hand side.
//
// Error control, the same for every method: a step's error estimate e is
// measured as err = max_i |e_i| / (accuracy max(1, |y_i|, |y_new_i|)),
// relative for components above 1 and absolute below (the convention of
// Simbody's integrators, so that the same `accuracy` means about the same).
// A step is accepted if err <= 1; the next one is h 0.9 err^(-1/(p+1)) for
// an error estimate of order p, within [0.2 h, largest h].

#include <Eigen/Dense>

#include <stdexcept>

namespace ehtm {

/// The right-hand side of y' = f(t, y), and (for the implicit methods) an
/// approximation of df/dy.
class OdeRightHandSide {
 public:
  virtual ~OdeRightHandSide() = default;
  /// f(t, y) into ydot. False if f cannot be evaluated there (a trial stage
  /// out of the model's domain): the step is retried smaller.
  virtual bool derivative(double t, const Eigen::VectorXd& y, Eigen::VectorXd& ydot) = 0;
  /// An approximation A of df/dy at (t, y), where f(t, y) = f0. Only the
  /// linearly implicit methods call it; explicit ones need no override.
  virtual void jacobian(double t, const Eigen::VectorXd& y, const Eigen::VectorXd& f0,
                        Eigen::MatrixXd& A);
};

struct OdeOptions {
  double accuracy{1e-5};     ///< see the error control above [-]
  double max_step_s{0.0};    ///< largest step [s]; 0: no limit
  double fixed_step_s{0.0};  ///< > 0: steps of this size, no error control [s]
  double initial_step_s{1e-3};
};

struct OdeCounts {
  long steps{};        ///< accepted steps
  long rejections{};   ///< rejected step attempts
  long evaluations{};  ///< calls of derivative() (stages; not the callers' step ends)
  long jacobians{};    ///< calls of jacobian()
};

/// Thrown when no step can be taken: the step fell below 1e-12 s (times
/// max(1, |t|)), either to meet the accuracy or because f could not be
/// evaluated (or was not finite) at any larger step.
class StepFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A one-step method with error control, as the run loop drives it.
class OdeMethod {
 public:
  virtual ~OdeMethod() = default;
  /// One accepted step from (t, y), where f(t, y) = f, ending at or before
  /// t_end (exactly at t_end if it reaches it). Writes y_new and returns the
  /// new time.
  virtual double step(OdeRightHandSide& rhs, double t, const Eigen::VectorXd& y,
                      const Eigen::VectorXd& f, double t_end, Eigen::VectorXd& y_new) = 0;
  /// f at the last accepted step's end if the method evaluated it there with
  /// its last call of derivative() (first same as last); else nullptr, and
  /// the caller evaluates it.
  virtual const Eigen::VectorXd* derivativeAtEnd() const { return nullptr; }
  /// The last accepted step's continuous extension of order 4, if the
  /// method has one: its term r5 beyond the step's ends and slopes, per
  /// component (common/quartic_extension.h); else nullptr (a cubic Hermite
  /// through the ends is the caller's).
  virtual const Eigen::VectorXd* continuousExtensionTerm() const { return nullptr; }
  /// Forget what the method carries between steps (at a restart, where f changed).
  virtual void restart() {}
  virtual const OdeCounts& counts() const = 0;
};

/// The length of the next attempt from t towards t_end: `proposed` (or the
/// fixed step), at most max_step_s; the step ends exactly at t_end if it
/// reaches it, and a remainder of up to two steps is split evenly rather
/// than leave a sliver. StepFailure if the step is below 1e-12 s times
/// max(1, |t|), saying what shrank it: the accuracy, or a right-hand side
/// that could not be evaluated in the last attempt (`unevaluable`).
struct PlannedStep {
  double h;
  bool last;  ///< the step ends at t_end
};
PlannedStep planStep(const OdeOptions& options, double proposed, double t, double t_end,
                     bool unevaluable);

/// The first step a method tries: the fixed step, or the initial one.
inline double firstStep(const OdeOptions& options) {
  return options.fixed_step_s > 0 ? options.fixed_step_s : options.initial_step_s;
}

/// StepFailure if a fixed step's attempt could not evaluate the right-hand
/// side (it cannot be retried smaller).
void requireEvaluatedFixedStep(const OdeOptions& options, bool evaluated);

/// err of the error control above for the error estimate e of a step from y
/// to y_new (NaN if any of them is not finite).
double errorNorm(double accuracy, const Eigen::VectorXd& y, const Eigen::VectorXd& y_new,
                 const Eigen::VectorXd& e);

/// The step factor 0.9 err^(-1/(order + 1)) in [0.2, largest].
double stepFactor(double err, int error_order, double largest);

}  // namespace ehtm
