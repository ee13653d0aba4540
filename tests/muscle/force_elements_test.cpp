#include <gtest/gtest.h>

#include <cmath>

#include "muscle/contractile_element.h"
#include "muscle/isometric_force_length.h"
#include "muscle/muscle_model.h"
#include "muscle/parallel_elastic_element.h"
#include "muscle/reference_muscles.h"
#include "muscle/serial_damping_element.h"
#include "muscle/serial_elastic_element.h"

namespace ehtm {
namespace {

TEST(IsometricForceLength, IsOneAtOptimumAndExpMinusOneOneWidthAway) {
  MuscleParameters p = testing::vivaBicepsLongHead();
  p.dW_asc = 0.3;  // distinct limbs, so each width is checked on its own side
  EXPECT_DOUBLE_EQ(isometricForceLength(p, p.l_CEopt), 1.0);
  EXPECT_NEAR(isometricForceLength(p, p.l_CEopt * (1.0 + p.dW_des)), std::exp(-1.0),
              1e-15);
  EXPECT_NEAR(isometricForceLength(p, p.l_CEopt * (1.0 - p.dW_asc)), std::exp(-1.0),
              1e-15);
  // Exponents: half a width away gives exp(-0.5^nu) on each limb.
  EXPECT_NEAR(isometricForceLength(p, p.l_CEopt * (1.0 + 0.5 * p.dW_des)),
              std::exp(-std::pow(0.5, p.nu_CEdes)), 1e-15);
  EXPECT_NEAR(isometricForceLength(p, p.l_CEopt * (1.0 - 0.5 * p.dW_asc)),
              std::exp(-std::pow(0.5, p.nu_CEasc)), 1e-15);
}

// The slopes (for the stiffness at rest) against central differences of the
// forces, on both limbs and about the PEE's rest length; at l_CEopt the slope
// is 0 from both sides (nu > 1), where a central difference is off by
// O(h^(nu - 1)).
TEST(IsometricForceLength, SlopeIsTheCentralDifferenceOfTheRelation) {
  for (double factor : {1.0, 0.8, 1.2}) {  // the Table 1 exponents, and pow's
    MuscleParameters p = testing::vivaBicepsLongHead();
    p.nu_CEdes *= factor;
    p.nu_CEasc *= factor;
    const double h = 1e-7 * p.l_CEopt;
    EXPECT_EQ(isometricForceLengthSlope(p, p.l_CEopt), 0.0);
    for (double l_rel : {0.5, 0.8, 0.97, 1.03, 1.3, 1.7}) {
      const double l = l_rel * p.l_CEopt;
      const double fd =
          (isometricForceLength(p, l + h) - isometricForceLength(p, l - h)) / (2 * h);
      EXPECT_NEAR(isometricForceLengthSlope(p, l), fd, 1e-6 / p.l_CEopt)
          << "l_CE/l_CEopt " << l_rel << " factor " << factor;
    }
  }
}

TEST(ParallelElasticElement, StiffnessIsTheCentralDifferenceOfTheForce) {
  const MuscleModel m(testing::vivaBicepsLongHead());
  const double l0 = m.derived().l_PEE0, h = 1e-8;
  EXPECT_EQ(parallelElasticStiffness(m, 0.9 * l0), 0.0);
  for (double l_rel : {1.01, 1.1, 1.4}) {
    const double l = l_rel * l0;
    const double fd =
        (parallelElasticForce(m, l + h) - parallelElasticForce(m, l - h)) / (2 * h);
    EXPECT_NEAR(parallelElasticStiffness(m, l), fd, 1e-6 * (1 + std::fabs(fd))) << l_rel;
  }
}

TEST(DerivedConstants, MatchTheMatlabReferenceMuscle) {
  const MuscleModel m(testing::haeufleMus01());
  // Values quoted for muscle_param_mus01.m (3-4 significant digits).
  EXPECT_NEAR(m.derived().K_PEE / 8.14e6, 1.0, 1e-3);
  EXPECT_NEAR(m.derived().d_SEmax / 514.5, 1.0, 1e-4);
  EXPECT_NEAR(m.derived().K_SEEl / 1.943e5, 1.0, 1e-3);
  EXPECT_NEAR(m.derived().l_PEE0, 0.9 * 0.092, 1e-15);
  EXPECT_NEAR(m.derived().l_SEEnll, 1.0425 * 0.172, 1e-15);
}

TEST(ParallelElasticElement, ZeroBelowRestLengthAndFPeeTimesFmaxAtOneWidth) {
  const MuscleModel m(testing::vivaBicepsLongHead());
  const MuscleParameters& p = m.params();
  EXPECT_EQ(parallelElasticForce(m, 0.5 * m.derived().l_PEE0), 0.0);
  EXPECT_EQ(parallelElasticForce(m, m.derived().l_PEE0), 0.0);
  // Eq. A6 is built so that F_PEE(l_CEopt (1 + dW_des)) = F_PEE F_max.
  EXPECT_NEAR(parallelElasticForce(m, p.l_CEopt * (1.0 + p.dW_des)), p.F_PEE * p.F_max,
              1e-9 * p.F_max);
  // Power law: doubling the stretch multiplies the force by 2^nu_PEE.
  const double s = 0.01 * p.l_CEopt;
  EXPECT_NEAR(parallelElasticForce(m, m.derived().l_PEE0 + 2 * s) /
                  parallelElasticForce(m, m.derived().l_PEE0 + s),
              std::pow(2.0, p.nu_PEE), 1e-12);
}

TEST(SerialElasticElement, ZeroAtAndBelowSlackLength) {
  const MuscleModel m(testing::vivaBicepsLongHead());
  EXPECT_EQ(serialElasticForce(m, m.params().l_SEE0), 0.0);
  EXPECT_EQ(serialElasticForce(m, 0.9 * m.params().l_SEE0), 0.0);
  EXPECT_GT(serialElasticForce(m, 1.001 * m.params().l_SEE0), 0.0);
}

TEST(SerialElasticElement, ValueAndSlopeContinuousAtTransition) {
  const MuscleModel m(testing::vivaBicepsLongHead());
  const double l = m.derived().l_SEEnll;
  const double h = 1e-7 * m.params().l_SEE0;
  const double below = serialElasticForce(m, l - h);
  const double above = serialElasticForce(m, l + h);
  const double at = serialElasticForce(m, l);
  EXPECT_NEAR(at, m.params().dF_SEE0, 1e-12 * m.params().F_max);
  // Toe region just below: K_SEEnl dl^nu_SEE -> dF_SEE0.
  const double toe_at =
      m.derived().K_SEEnl * std::pow(l - m.params().l_SEE0, m.derived().nu_SEE);
  EXPECT_NEAR(toe_at, m.params().dF_SEE0, 1e-9 * m.params().F_max);
  // One-sided slopes agree with each other and with K_SEEl.
  const double slope_left = (at - below) / h;
  const double slope_right = (above - at) / h;
  EXPECT_NEAR(slope_right / m.derived().K_SEEl, 1.0, 1e-6);
  EXPECT_NEAR(slope_left / m.derived().K_SEEl, 1.0, 1e-5);
}

TEST(SerialDampingElement, MatchesEquationA9) {
  const MuscleModel m(testing::haeufleMus01());
  const double F_CE = 500.0, F_PEE = 100.0, v_MTU = 0.3, v_CE = -0.1;
  const double expected = 514.4927536231884 * ((1 - 0.01) * 600.0 / 1420.0 + 0.01) * 0.4;
  EXPECT_NEAR(serialDampingForce(m, F_CE, F_PEE, v_MTU, v_CE), expected, 1e-9);
}

TEST(ContractileElement, IsometricValueMaxShorteningSpeedAndEccentricSlope) {
  const MuscleParameters p = testing::vivaBicepsLongHead();
  const double q = 0.7;
  const double l_CE = 0.95 * p.l_CEopt;
  const double F_isom = isometricForceLength(p, l_CE);
  const HillConstants con = concentricHillConstants(p, l_CE, F_isom, q);
  const HillConstants ecc = eccentricHillConstants(p, con, F_isom, q);
  EXPECT_NEAR(contractileForce(p, con, F_isom, q, 0.0), p.F_max * q * F_isom, 1e-9);
  EXPECT_NEAR(contractileForce(p, ecc, F_isom, q, 0.0), p.F_max * q * F_isom, 1e-9);
  // Zero force at v = -l_CEopt B_rel q F_isom / A_rel.
  const double v_max = -p.l_CEopt * con.B_rel * q * F_isom / con.A_rel;
  EXPECT_NEAR(contractileForce(p, con, F_isom, q, v_max), 0.0, 1e-9);
  // Eccentric asymptote F_ecc q F_isom F_max.
  EXPECT_NEAR(contractileForce(p, ecc, F_isom, q, 1e9) / (p.F_max * q * F_isom), p.F_ecc,
              1e-6);
  // The eccentric slope at v = 0 is S_ecc times the concentric one.
  const double h = 1e-8;
  const double slope_con = (contractileForce(p, con, F_isom, q, 0.0) -
                            contractileForce(p, con, F_isom, q, -h)) /
                           h;
  const double slope_ecc = (contractileForce(p, ecc, F_isom, q, h) -
                            contractileForce(p, ecc, F_isom, q, 0.0)) /
                           h;
  EXPECT_NEAR(slope_ecc / slope_con, p.S_ecc, 1e-5);
}

}  // namespace
}  // namespace ehtm
