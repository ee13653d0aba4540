#pragma once
// An explicit Runge-Kutta method with error control, for y' = f(t, y):
// DOPRI5, the 5(4) pair of Dormand and Prince (1980), "A family of embedded
// Runge-Kutta formulae", J. Comput. Appl. Math. 6, 19-26 (the tableau as in
// Hairer, Norsett and Wanner, Solving ODEs I, 2nd ed., table II.5.2).
// Pure maths (Eigen, no Simbody).
//
//   k_i = f(t + c_i h, y + h sum_{j<i} a_ij k_j),  i = 1..7,
//   y_new = y + h sum_i b_i k_i  (order 5),  error = h sum_i (b_i - bhat_i) k_i
//   (bhat: order 4),
// First same as last: the seventh stage is f(t + h, y_new), the next step's
// first, so an accepted step costs six evaluations of f.
//
// Why it fits the arm: an explicit method of order 5 takes fewer steps for
// the same accuracy than Simbody's RK Merson (order 4, five evaluations), and
// its stability region reaches about -3.3 / h on the real axis. At rest and
// under delay accuracy sets the steps; in the movements of an undelayed
// hybrid run that bound on the active muscles' activation mode does
// (docs/performance.md, "Why an explicit method cannot meet them"). One
// step reads f only inside [t, t + h], so a delayed feedback reads only its
// accepted history (the delay line's contract, step <= delay).
//
// Error control as ode/ode_method.h says (error estimate of order 4), with
// Lund's PI stabilisation of the step (as in Hairer's dopri5, beta = 0.04):
// after an accepted step the next is h 0.9 err^(-0.17) err_prev^0.04, within
// [0.2 h, 5 h] (not above h after a rejection); after a rejection h 0.9
// err^(-1/5), at least 0.2 h. The PI term damps the accept-reject cycles
// of steps at the edge of the method's stability region (the fibres' stiff
// modes), which a pure err^(-1/5) rule keeps repeating.

#include <Eigen/Dense>

#include "ode/ode_method.h"

namespace ehtm {

class DormandPrince final : public OdeMethod {
 public:
  DormandPrince(int n, const OdeOptions& options);

  double step(OdeRightHandSide& rhs, double t, const Eigen::VectorXd& y,
              const Eigen::VectorXd& f, double t_end, Eigen::VectorXd& y_new) override;
  /// After an accepted step: f(t_new, y_new), from the last call of
  /// derivative(), which was made at exactly that point.
  const Eigen::VectorXd* derivativeAtEnd() const override { return &k_[6]; }
  /// Shampine's (1986) extension of order 4, as in Hairer's dopri5: a
  /// delayed feedback read from it (control/delay_line.h) has a slope that
  /// jumps by O(h^3) at past step ends, not the O(h^2) of a cubic Hermite,
  /// which a step across such a point pays for in its error.
  const Eigen::VectorXd* continuousExtensionTerm() const override { return &dense_; }
  const OdeCounts& counts() const override { return counts_; }
  /// The step the next call tries first [s].
  double proposedStep() const { return h_; }

 private:
  /// One attempt with step h; false if a stage could not be evaluated.
  bool attempt(OdeRightHandSide& rhs, double t, const Eigen::VectorXd& y,
               const Eigen::VectorXd& f, double h, Eigen::VectorXd& y_new, double* err);

  /// The step factor after an accepted step with error err.
  double piFactor(double err, double largest) const;

  OdeOptions options_;
  double h_;
  double previous_err_{1e-4};  ///< err of the last accepted step (at least 1e-4)
  bool unevaluable_{false};    ///< the last attempt could not evaluate f
  Eigen::VectorXd k_[7], stage_y_, error_, dense_;
  OdeCounts counts_;
};

}  // namespace ehtm
