// Table 1's powers (muscle/table1_power.h): within 2 ulp of std::pow for
// the exponents it computes by square roots and products, std::pow itself
// for any other.

#include "muscle/table1_power.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>

namespace ehtm {
namespace {

// Distance in units in the last place between two positive doubles.
std::int64_t ulps(double a, double b) {
  std::int64_t ia, ib;
  std::memcpy(&ia, &a, sizeof a);
  std::memcpy(&ib, &b, sizeof b);
  return ia > ib ? ia - ib : ib - ia;
}

TEST(Table1Power, TableExponentsAreWithinTwoUlpOfPow) {
  for (double e : {1.5, 2.5, 3.0}) {
    for (double x = 1e-9; x < 50.0; x *= 1.0137) {
      EXPECT_LE(ulps(tablePower(x, e), std::pow(x, e)), 2) << "x " << x << " e " << e;
    }
    EXPECT_EQ(tablePower(0.0, e), 0.0);
  }
}

TEST(Table1Power, OtherExponentsArePowsOwn) {
  for (double e : {1.125, 2.0, 2.5000000000000004, 3.75}) {
    for (double x = 1e-6; x < 10.0; x *= 1.37) EXPECT_EQ(tablePower(x, e), std::pow(x, e));
  }
}

TEST(Table1Power, ANegativeBaseIsNaNForTheHalfPowersAsWithPow) {
  EXPECT_TRUE(std::isnan(tablePower(-0.25, 1.5)));
  EXPECT_TRUE(std::isnan(tablePower(-0.25, 2.5)));
  EXPECT_EQ(tablePower(-0.5, 3.0), std::pow(-0.5, 3.0));
}

}  // namespace
}  // namespace ehtm
