// What sets dormand_prince's steps on the 3 s hybrid run of the female arm:
// (1) the steps in the two movements (0-0.3 s and 1.5-1.8 s) and at rest at
// accuracies from the default to 100 times looser, counted as the steps of
// runs that end at 0.3, 1.5 and 1.8 s; (2) the eigenvalue of largest modulus
// of the direct right-hand side's Jacobian (central differences) at times
// through the run, the state its mode lives in, and the step at which
// DOPRI5 stays stable on it (its stability region reaches about -3.3 on the
// real axis). If the movements' steps stay when the accuracy loosens and
// match that bound, stability sets them, not accuracy.

#include "stiffness.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <string>
#include <vector>

#include "arm/arm_system.h"
#include "experiment/kistemaker_run.h"

namespace ehtm::bench {

namespace {

// DOPRI5's stability region on the negative real axis: |h lambda| < 3.3
// (Hairer and Wanner, Solving ODEs II, section IV.2, fig. 2.1).
constexpr double kDopri5RealStability = 3.3;

long stepsUntil(const ArmModel& female, const EquilibriumSet& eps, KistemakerProtocol p,
                double end_s, long* evaluations) {
  p.end_time_s = end_s;
  // A run that ends at a switch has none there (the same steps before it).
  while (!p.switch_times_s.empty() && p.switch_times_s.back() >= end_s) {
    p.switch_times_s.pop_back();
    p.target_angles_deg.pop_back();
  }
  const KistemakerRun run =
      runKistemaker(female, eps, ControllerRow(ControllerType::kHybridKistemaker), p, {});
  *evaluations = run.stats.realizations;
  return run.stats.steps;
}

// The state a mode lives in: the component of its eigenvector of largest modulus.
std::string componentName(const ArmStateLayout& layout, const ArmModel& model, int c) {
  if (c == layout.q) return "elbow angle";
  if (c == layout.u) return "elbow speed";
  for (std::size_t i = 0; i < layout.fibre.size(); ++i) {
    if (layout.fibre[i] == c) return model.muscles[i].id + " fibre";
    if (layout.activation[i] == c) return model.muscles[i].id + " activation";
  }
  return "component " + std::to_string(c);
}

}  // namespace

void benchStiffness(const ArmModel& female, const EquilibriumSet& eps,
                    const KistemakerProtocol& base) {
  std::printf(
      "\nWhat sets dormand_prince's steps (3 s hybrid, female arm, no delay): steps in "
      "the movements (0-0.3 s, 1.5-1.8 s) and at rest\n\n| accuracy | steps in the "
      "movements | mean step there | steps at rest | mean step there | evaluations |\n"
      "|---|---|---|---|---|---|\n");
  for (double accuracy : {base.integrator.accuracyFor(false), 1e-5, 1e-4}) {
    KistemakerProtocol p = base;
    p.delay_s = 0;
    p.integrator.kind = IntegratorKind::kDormandPrince;
    p.integrator.accuracy = accuracy;
    long e03 = 0, e15 = 0, e18 = 0, e30 = 0;
    const long s03 = stepsUntil(female, eps, p, 0.3, &e03);
    const long s15 = stepsUntil(female, eps, p, 1.5, &e15);
    const long s18 = stepsUntil(female, eps, p, 1.8, &e18);
    const long s30 = stepsUntil(female, eps, p, 3.0, &e30);
    const long moving = s03 + (s18 - s15), resting = s30 - moving;
    std::printf("| %g | %ld | %.2f ms | %ld | %.2f ms | %ld |\n", accuracy, moving,
                0.6e3 / moving, resting, 2.4e3 / resting, e30);
  }

  std::printf(
      "\nThe direct right-hand side's stiffest mode along the same run (default "
      "accuracy): eigenvalue of largest modulus of its Jacobian, the state it lives in, "
      "and the longest step at which DOPRI5 is stable on it (%.1f / |lambda|)\n\n| t | "
      "eigenvalue | mode's main state | DOPRI5's stable step |\n|---|---|---|---|\n",
      kDopri5RealStability);
  const double times[] = {0.05, 0.15, 0.25, 1.0, 1.6, 1.7, 1.75, 2.5};
  KistemakerProtocol p = base;
  p.delay_s = 0;
  p.integrator.kind = IntegratorKind::kDormandPrince;
  runKistemaker(
      female, eps, ControllerRow(ControllerType::kHybridKistemaker), p,
      [&](const ArmSystem& arm, const SimTK::State& s) {
        if (std::none_of(std::begin(times), std::end(times),
                         [&](double t) { return std::fabs(s.getTime() - t) < 1e-9; }))
          return;
        const ArmDynamics& d = arm.dynamics();
        const ArmStepContext context = arm.stepContext(s);
        const int n = d.layout().size;
        Eigen::VectorXd y(n), up(n), down(n);
        for (int i = 0; i < n; ++i) y[i] = s.getY()[i];
        Eigen::MatrixXd J(n, n);
        for (int j = 0; j < n; ++j) {
          const double h = 1e-7 * std::max(1.0, std::fabs(y[j]));
          Eigen::VectorXd z = y;
          z[j] = y[j] + h;
          d.derivatives(context, s.getTime(), z.data(), up.data());
          z[j] = y[j] - h;
          d.derivatives(context, s.getTime(), z.data(), down.data());
          J.col(j) = (up - down) / (2 * h);
        }
        const Eigen::EigenSolver<Eigen::MatrixXd> solver(J);
        int k = 0;
        for (int i = 1; i < n; ++i)
          if (std::abs(solver.eigenvalues()[i]) > std::abs(solver.eigenvalues()[k]))
            k = i;
        const std::complex<double> lambda = solver.eigenvalues()[k];
        int c = 0;
        for (int i = 1; i < n; ++i)
          if (std::abs(solver.eigenvectors()(i, k)) >
              std::abs(solver.eigenvectors()(c, k)))
            c = i;
        std::printf("| %.2f s | %.0f %+.0fi 1/s | %s | %.2f ms |\n", s.getTime(),
                    lambda.real(), lambda.imag(),
                    componentName(d.layout(), female, c).c_str(),
                    1e3 * kDopri5RealStability / std::abs(lambda));
      });
}

}  // namespace ehtm::bench
