#pragma once
// A linearly implicit Rosenbrock-W method with error control, for y' = f(t, y):
// ROS34PW2 of Rang and Angermann (2005), "New Rosenbrock W-methods of order 3
// for partial differential algebraic equations of index 1", BIT 45, 761-787.
// Pure maths (Eigen, no Simbody): the run loop drives it over Simbody's
// realizations (OdeStepper in sim/run_simulation.cpp).
//
// With W = I - h gamma A, one step solves four linear systems with the same W,
//   W k_i = h f(t + alpha_i h, y + sum_{j<i} alpha_ij k_j) + h A sum_{j<i} gamma_ij k_j,
//   y_new = y + sum_i b_i k_i,  error = sum_i (b_i - bhat_i) k_i,
// four evaluations of f (the first is f at the step's start, which the caller
// has from the last step's end) and one LU factorisation.
//
// Why this method fits the muscle model:
// - Order 3 (embedded order 2), stiffly accurate and L-stable: the fibre and
//   activation modes (eigenvalues to about -3,000 1/s on the arm) are damped
//   at any step, so the step follows the motion, not the stiffness. (On the
//   arm protocols the motion sets the steps anyway: docs/performance.md.)
// - A W-method: its order holds for ANY matrix A, not only the exact Jacobian
//   df/dy. So A may be lagged over steps and approximate: the arm's comes
//   from four grouped finite differences (JacobianGroup and JacobianTension
//   in sim/run_simulation.h), and df/dt is left out
//   (a non-autonomous problem is the autonomous one with t a state whose
//   column of A is taken as 0, which a W-method allows).
// - One step uses f only inside [t, t + h]: a delayed feedback reads only
//   its accepted history (the delay line's contract, step <= delay).
//
// Error control as ode/ode_method.h says, with an error estimate of order 2:
// the next step is h 0.9 err^(-1/3), within [0.2 h, 4 h].

#include <Eigen/Dense>

#include "ode/ode_method.h"

namespace ehtm {

struct RosenbrockWOptions : OdeOptions {
  /// Accepted steps a matrix A is used for before it is evaluated again; it
  /// is also evaluated again after a rejected step and at every restart.
  int jacobian_reuse_steps{5};
};

class RosenbrockW final : public OdeMethod {
 public:
  RosenbrockW(int n, const RosenbrockWOptions& options);

  /// Forget the matrix A (at a restart, where f changed).
  void restart() override { jacobian_age_ = -1; }

  /// One accepted step from (t, y), where f(t, y) = f, ending at or before
  /// t_end (exactly at t_end if it reaches it). Writes y_new and returns the
  /// new time. The caller evaluates f at the new point for the next call.
  double step(OdeRightHandSide& rhs, double t, const Eigen::VectorXd& y,
              const Eigen::VectorXd& f, double t_end, Eigen::VectorXd& y_new) override;

  const OdeCounts& counts() const override { return counts_; }
  /// The step the next call tries first [s].
  double proposedStep() const { return h_; }

 private:
  /// One attempt with step h; false if a stage could not be evaluated.
  bool attempt(OdeRightHandSide& rhs, double t, const Eigen::VectorXd& y,
               const Eigen::VectorXd& f, double h, Eigen::VectorXd& y_new, double* err);

  RosenbrockWOptions options_;
  double h_;
  bool unevaluable_{false};  ///< the last attempt could not evaluate f
  int jacobian_age_{-1};     ///< accepted steps since A was evaluated; -1: none
  double factored_h_{0.0};
  Eigen::MatrixXd A_, W_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  Eigen::VectorXd k_[4], stage_y_, stage_f_, rhs_vec_, error_;
  OdeCounts counts_;
};

}  // namespace ehtm
