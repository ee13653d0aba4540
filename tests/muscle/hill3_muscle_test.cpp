#include "muscle/hill3_muscle.h"

#include <gtest/gtest.h>

#include "muscle/isometric_force_length.h"
#include "muscle/reference_muscles.h"

namespace ehtm {
namespace {

TEST(Hill3Muscle, IsometricForceIsFmaxQFisomPlusPee) {
  const MuscleModel m(testing::vivaBicepsLongHead());
  const MuscleParameters& p = m.params();
  for (double l_rel : {0.7, 0.9, 1.0, 1.2}) {
    const double l = l_rel * p.l_CEopt;
    const Hill3Result r = hill3Forces(m, l, 0.0, 0.6);
    EXPECT_NEAR(r.F_CE, p.F_max * 0.6 * isometricForceLength(p, l), 1e-9);
    EXPECT_EQ(r.F_damp, 0.0);
    EXPECT_NEAR(r.F_MTU, r.F_CE + r.F_PEE, 1e-12);
  }
}

TEST(Hill3Muscle, NoForceWithoutActivationBelowThePeeRestLength) {
  const MuscleModel m(testing::vivaBicepsLongHead());
  const double l = 0.9 * m.params().l_CEopt;  // below L_PEE0 = 0.95
  EXPECT_EQ(hill3Forces(m, l, 0.0, 0.0).F_MTU, 0.0);
}

TEST(Hill3Muscle, ForceVelocityAtZeroAndAtMaximumShorteningSpeed) {
  const MuscleModel m(testing::vivaBicepsLongHead());
  const MuscleParameters& p = m.params();
  const double l = p.l_CEopt, q = 1.0;
  const double v_max = p.l_CEopt * p.B_rel0 * q / p.A_rel0;  // F_isom(l_CEopt) = 1
  EXPECT_NEAR(hill3Forces(m, l, 0.0, q).F_CE, p.F_max, 1e-9);
  EXPECT_NEAR(hill3Forces(m, l, -v_max, q).F_CE, 0.0, 1e-9);
  EXPECT_EQ(hill3Forces(m, l, -2 * v_max, q).F_CE, 0.0);  // no pushing beyond v_max
  // Half way to v_max the hyperbola gives F_max A (1 - 1/2) / (1/2 + A) ... check the
  // Hill form: (F + a)(v + b) = (F0 + a) b with a = A F_max, b = B l_CEopt.
  const double v = -0.5 * v_max;
  const double F = hill3Forces(m, l, v, q).F_CE;
  const double a = p.A_rel0 * p.F_max, b = p.B_rel0 * p.l_CEopt;
  EXPECT_NEAR((F + a) * (-v + b), (p.F_max + a) * b, 1e-6 * p.F_max * b);
  // Eccentric: above isometric, below the F_ecc asymptote.
  const double F_ecc = hill3Forces(m, l, 0.5, q).F_CE;
  EXPECT_GT(F_ecc, p.F_max);
  EXPECT_LT(F_ecc, p.F_ecc * p.F_max);
}

}  // namespace
}  // namespace ehtm
