#include "muscle/contraction_dynamics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "muscle/contractile_element.h"
#include "muscle/initial_equilibrium.h"
#include "muscle/isometric_force_length.h"
#include "muscle/parallel_elastic_element.h"
#include "muscle/reference_muscles.h"
#include "muscle/serial_elastic_element.h"

namespace ehtm {
namespace {

double balanceResidual(const ContractionResult& r) {
  return r.F_CE + r.F_PEE - r.F_SEE - r.F_SDE;
}

// Eq. A2 over random states of both branches, for two parameter sets.
void checkForceBalance(const MuscleParameters& params, unsigned seed) {
  const MuscleModel m(params);
  const MuscleParameters& p = m.params();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> l_rel(0.4, 1.7);
  std::uniform_real_distribution<double> tendon_strain(-0.01, 0.08);
  std::uniform_real_distribution<double> v_rel(-8.0, 8.0);  // l_CEopt / s
  std::uniform_real_distribution<double> activity(0.005, 1.0);
  int concentric = 0, eccentric = 0, flagged = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    ContractionState x;
    x.l_CE = l_rel(rng) * p.l_CEopt;
    x.l_MTU = x.l_CE + p.l_SEE0 * (1.0 + tendon_strain(rng));
    x.v_MTU = v_rel(rng) * p.l_CEopt;
    x.q = activity(rng);
    const ContractionResult r = contractionDynamics(m, x);
    ASSERT_TRUE(std::isfinite(r.v_CE) && std::isfinite(r.F_MTU)) << "state " << i;
    if (r.discriminant_negative || r.length_guard) {
      ++flagged;
      continue;
    }
    (r.branch == ContractionBranch::kConcentric ? concentric : eccentric)++;
    ASSERT_LT(std::fabs(balanceResidual(r)), 1e-9 * p.F_max)
        << "seed " << seed << " state " << i << ": l_CE " << x.l_CE << " l_MTU "
        << x.l_MTU << " v_MTU " << x.v_MTU << " q " << x.q << " v_CE " << r.v_CE;
    // The branch is consistent with the sign of the returned speed.
    if (r.branch == ContractionBranch::kConcentric) {
      ASSERT_LE(r.v_CE, 0.0);
    }
    // F_CE lies on the Hill curve of its branch (Eq. A3 with the documented constants).
    const double F_isom = isometricForceLength(p, x.l_CE);
    const HillConstants con = concentricHillConstants(p, x.l_CE, F_isom, x.q);
    const HillConstants hill = r.branch == ContractionBranch::kConcentric
                                   ? con
                                   : eccentricHillConstants(p, con, F_isom, x.q);
    ASSERT_NEAR(r.F_CE, contractileForce(p, hill, F_isom, x.q, r.v_CE), 1e-9 * p.F_max);
    ASSERT_NEAR(r.F_PEE, parallelElasticForce(m, x.l_CE), 1e-12 * p.F_max);
    ASSERT_NEAR(r.F_SEE, serialElasticForce(m, x.l_MTU - x.l_CE), 1e-12 * p.F_max);
  }
  std::printf("seed %u: %d concentric, %d eccentric, %d flagged of %d\n", seed,
              concentric, eccentric, flagged, n);
  EXPECT_GT(concentric, n / 10);
  EXPECT_GT(eccentric, n / 10);
  EXPECT_LT(flagged, n / 100);
}

TEST(ContractionDynamics, ForceBalanceHoldsOnBothBranchesTable1Muscle) {
  checkForceBalance(testing::vivaBicepsLongHead(), 20261213u);
}

TEST(ContractionDynamics, ForceBalanceHoldsOnBothBranchesMatlabReferenceMuscle) {
  checkForceBalance(testing::haeufleMus01(), 42u);
}

TEST(ContractionDynamics, ZeroSpeedAtIsometricEquilibrium) {
  const MuscleModel m(testing::vivaBicepsLongHead());
  const double l_MTU = 0.30;
  for (double q : {0.005, 0.3, 1.0}) {
    MuscleParameters p = m.params();
    p.activation.model = ActivationModel::kConstant;
    p.activation.q = q;
    const MuscleModel mq(p);
    const FibreEquilibrium eq = solveFibreEquilibrium(mq, l_MTU, 0.0);
    const ContractionResult r = contractionDynamics(mq, {eq.l_CE, l_MTU, 0.0, q});
    EXPECT_NEAR(r.v_CE, 0.0, 1e-12) << "q = " << q;
    EXPECT_NEAR(r.F_SDE, 0.0, 1e-9);
  }
}

TEST(ContractionDynamics, SpeedContinuousWhereTheBranchChanges) {
  const MuscleModel m(testing::vivaBicepsLongHead());
  const double q = 0.6, l_MTU = 0.31;
  MuscleParameters p = m.params();
  p.activation.model = ActivationModel::kConstant;
  p.activation.q = q;
  const MuscleModel mq(p);
  const double l_CE = solveFibreEquilibrium(mq, l_MTU, 0.0).l_CE;
  // Stepping v_MTU through 0 moves v_CE through 0, from one branch to the other.
  double previous = contractionDynamics(mq, {l_CE, l_MTU, -1e-3, q}).v_CE;
  ASSERT_LT(previous, 0.0);
  bool crossed = false;
  for (int i = 1; i <= 2000; ++i) {
    const double v_MTU = -1e-3 + i * 1e-6;
    const ContractionResult r = contractionDynamics(mq, {l_CE, l_MTU, v_MTU, q});
    // Neighbouring v_MTU 1e-6 m/s apart give v_CE no more than 1e-6 m/s apart.
    ASSERT_LT(std::fabs(r.v_CE - previous), 1e-6) << "at v_MTU " << v_MTU;
    crossed = crossed || r.branch == ContractionBranch::kEccentric;
    previous = r.v_CE;
  }
  EXPECT_TRUE(crossed);
  EXPECT_GT(previous, 0.0);
}

TEST(ContractionDynamics, GuardStopsShorteningAtMinimumFibreLength) {
  const MuscleModel m(testing::vivaBicepsLongHead());
  // A slack tendon and a shortening MTU: the fibre would shorten further.
  const double l_CE = 0.005 * m.params().l_CEopt;
  const ContractionResult r =
      contractionDynamics(m, {l_CE, l_CE + 0.99 * m.params().l_SEE0, -0.5, 1.0});
  EXPECT_TRUE(r.length_guard);
  EXPECT_EQ(r.v_CE, 0.0);
}

}  // namespace
}  // namespace ehtm
