#include "muscle/initial_equilibrium.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "muscle/activation_dynamics.h"
#include "muscle/contraction_dynamics.h"
#include "muscle/reference_muscles.h"

namespace ehtm {
namespace {

class InitialEquilibriumTest : public ::testing::TestWithParam<ActivationModel> {
 protected:
  // The biceps long head with this activation model at rest at five MTU
  // lengths and three stimulations: f(muscle, l_MTU, activation state).
  template <class F>
  void atRest(F f) const {
    MuscleParameters p = testing::vivaBicepsLongHead();
    p.activation.model = GetParam();
    p.activation.q = 0.8;
    const MuscleModel m(p);
    for (double stretch : {0.75, 0.9, 1.0, 1.1, 1.3}) {
      for (double stim : {0.0, 0.2, 1.0}) {
        SCOPED_TRACE("stretch " + std::to_string(stretch) + " stim " +
                     std::to_string(stim));
        f(m, stretch * (p.l_CEopt + p.l_SEE0), steadyActivationState(p.activation, stim));
      }
    }
  }
};

TEST_P(InitialEquilibriumTest, ResidualTinyAndFibreInsideTheMtu) {
  atRest([](const MuscleModel& m, double l_MTU, double state) {
    const MuscleParameters& p = m.params();
    const FibreEquilibrium eq = solveFibreEquilibrium(m, l_MTU, state);
    EXPECT_GT(eq.l_CE, 0.0);
    EXPECT_LT(eq.l_CE, l_MTU);
    EXPECT_LT(std::fabs(eq.residual), 1e-9 * p.F_max);
    EXPECT_DOUBLE_EQ(eq.q, activity(p.activation, state, eq.l_CE / p.l_CEopt));
    // Independent check: the balance residual recomputed from the element forces.
    EXPECT_LT(std::fabs(isometricBalanceResidual(m, eq.l_CE, l_MTU, eq.q)),
              1e-9 * p.F_max);
    // The contraction dynamics agree that nothing moves there.
    const ContractionResult r = contractionDynamics(m, {eq.l_CE, l_MTU, 0.0, eq.q});
    EXPECT_NEAR(r.v_CE, 0.0, 1e-9 * p.l_CEopt);
  });
}

// The root against plain bisection of the residual on the whole [0, l_MTU]
// (umat41's interval; where it changes sign once the two must agree), and
// the same root from a hint: at the root, inside its bracket of 1e-4
// l_CEopt, just outside it and far away (those fall back), and none.
TEST_P(InitialEquilibriumTest, EveryBracketAndHintGiveTheRootOfTheWholeInterval) {
  atRest([](const MuscleModel& m, double l_MTU, double state) {
    const MuscleParameters& p = m.params();
    const auto residual = [&](double l) {
      return isometricBalanceResidual(m, l, l_MTU,
                                      activity(p.activation, state, l / p.l_CEopt));
    };
    double lo = 0, hi = l_MTU;
    for (int k = 0; k < 200 && hi - lo > 1e-15; ++k) {
      const double mid = 0.5 * (lo + hi);
      (residual(mid) > 0 ? lo : hi) = mid;
    }
    const double tolerance = 1e-13;  // [m]
    const FibreEquilibrium eq = solveFibreEquilibrium(m, l_MTU, state);
    EXPECT_NEAR(eq.l_CE, lo, tolerance);
    const double d = 1e-4 * p.l_CEopt;
    for (double hint : {eq.l_CE, eq.l_CE + 0.5 * d, eq.l_CE - 0.7 * d, eq.l_CE + 3 * d,
                        eq.l_CE - 40 * d, -1.0, 2 * l_MTU, std::nan("")}) {
      const FibreEquilibrium hinted = solveFibreEquilibrium(m, l_MTU, state, hint);
      EXPECT_NEAR(hinted.l_CE, eq.l_CE, tolerance) << "hint " << hint;
      EXPECT_LT(std::fabs(hinted.residual), 1e-9 * p.F_max);
      EXPECT_DOUBLE_EQ(hinted.q, activity(p.activation, state, hinted.l_CE / p.l_CEopt));
    }
  });
}

// The closed-form stiffness at rest against central differences of the
// resting MTU force (each side's fibre re-equilibrated, the state held), for
// the EHTM and the three-element muscle, on both force-length limbs (not at
// l_CEopt itself, where F_isom's second derivative jumps and a central
// difference is off by O(h^(nu - 1)); the slope there is 0 on both sides).
TEST_P(InitialEquilibriumTest, RestingStiffnessIsTheCentralDifferenceOfTheForce) {
  MuscleParameters p = testing::vivaBicepsLongHead();
  p.activation.model = GetParam();
  p.activation.q = 0.8;
  const MuscleModel m(p);
  const double l_opt_mtu = p.l_CEopt + p.l_SEE0, h = 1e-7;
  for (MuscleType type : {MuscleType::kEhtm, MuscleType::kHill3}) {
    for (double stretch : {0.9, 0.98, 1.02, 1.1, 1.25}) {
      for (double stim : {0.0, 0.2, 1.0}) {
        const double l = stretch * l_opt_mtu;
        const double state = steadyActivationState(p.activation, stim);
        const double fd = (restingMuscle(m, type, l + h, state).F_MTU -
                           restingMuscle(m, type, l - h, state).F_MTU) /
                          (2 * h);
        EXPECT_NEAR(restingMuscle(m, type, l, state).stiffness_N_per_m, fd,
                    1e-5 * (1 + std::fabs(fd)))
            << (type == MuscleType::kEhtm ? "EHTM" : "Hill3") << " stretch " << stretch
            << " stim " << stim;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllActivationModels, InitialEquilibriumTest,
                         ::testing::Values(ActivationModel::kZajac,
                                           ActivationModel::kHatze,
                                           ActivationModel::kHatzeSimplified,
                                           ActivationModel::kConstant),
                         [](const ::testing::TestParamInfo<ActivationModel>& info) {
                           return std::string(activationModelName(info.param));
                         });

TEST(InitialEquilibrium, FullyActiveFibreAtOptimumCarriesFmaxThroughTheTendon) {
  MuscleParameters p = testing::vivaBicepsLongHead();
  p.activation.model = ActivationModel::kConstant;
  p.activation.q = 1.0;
  const MuscleModel m(p);
  // Put the fibre at l_CEopt: the tendon must then carry F_max + F_PEE(l_CEopt).
  // (L_PEE0 = 0.95, so the PEE is stretched there.) On the linear part of the
  // SEE that fixes l_SEE in closed form.
  const double F_total =
      p.F_max + m.derived().K_PEE * std::pow(p.l_CEopt - m.derived().l_PEE0, p.nu_PEE);
  const double l_SEE = m.derived().l_SEEnll + (F_total - p.dF_SEE0) / m.derived().K_SEEl;
  const FibreEquilibrium eq = solveFibreEquilibrium(m, p.l_CEopt + l_SEE, 0.0);
  EXPECT_NEAR(eq.l_CE, p.l_CEopt, 1e-12);
}

TEST(InitialEquilibrium, SlackMtuHasNoEquilibrium) {
  const MuscleModel m(testing::vivaBicepsLongHead());
  EXPECT_THROW(solveFibreEquilibrium(m, 0.9 * m.params().l_SEE0, 0.0),
               std::runtime_error);
}

}  // namespace
}  // namespace ehtm
