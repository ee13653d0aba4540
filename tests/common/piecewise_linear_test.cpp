#include "common/piecewise_linear.h"

#include <gtest/gtest.h>

#include <string>

#include "common/input_error.h"

namespace ehtm {
namespace {

TEST(PiecewiseLinear, InterpolatesAndHoldsEnds) {
  const PiecewiseLinear f({{0.0, 1.0}, {2.0, 3.0}}, "f");
  EXPECT_DOUBLE_EQ(f.value(-1.0), 1.0);
  EXPECT_DOUBLE_EQ(f.value(1.0), 2.0);
  EXPECT_DOUBLE_EQ(f.value(5.0), 3.0);
  EXPECT_DOUBLE_EQ(f.slope(1.0), 1.0);
  EXPECT_DOUBLE_EQ(f.slope(3.0), 0.0);
}

TEST(PiecewiseLinear, TwoPointsAtOneTimeMakeARightContinuousStep) {
  const PiecewiseLinear f = PiecewiseLinear::parse("0:0,0.1:0,0.1:1,1.1:1,1.1:0", "stim");
  EXPECT_DOUBLE_EQ(f.value(0.0999), 0.0);
  EXPECT_DOUBLE_EQ(f.value(0.1), 1.0);
  EXPECT_DOUBLE_EQ(f.value(1.1), 0.0);
  EXPECT_EQ(f.breakpoints(), (std::vector<double>{0.0, 0.1, 1.1}));
  EXPECT_DOUBLE_EQ(f.maxValue(), 1.0);
}

TEST(PiecewiseLinear, PieceInForceIsExtendedPastItsEnd) {
  const PiecewiseLinear f({{0.0, 0.0}, {1.0, 1.0}, {1.0, 5.0}}, "f");
  // Until the switch at t = 1 is made, the ramp continues linearly.
  EXPECT_DOUBLE_EQ(f.valueOnPiece(0.5, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(f.valueOnPiece(0.5, 1.01), 1.01);
  EXPECT_DOUBLE_EQ(f.valueOnPiece(1.0, 1.01), 5.0);
  EXPECT_DOUBLE_EQ(f.slopeOnPiece(0.5, 1.01), 1.0);
}

std::string errorOf(const std::string& text) {
  try {
    PiecewiseLinear::parse(text, "--stim");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PiecewiseLinear, BadTextIsAnErrorThatNamesTheOption) {
  EXPECT_NE(errorOf("0:0,abc").find("--stim: 'abc' is not a time:value pair"),
            std::string::npos);
  EXPECT_NE(errorOf("0:0,1:1x").find("'1:1x'"), std::string::npos);
  EXPECT_NE(errorOf("1:0,0:1").find("times must not decrease"), std::string::npos);
  EXPECT_NE(errorOf("0:0,1:0,1:1,1:2").find("more than two points"), std::string::npos);
  EXPECT_NE(errorOf("").find("at least one point"), std::string::npos);
}

}  // namespace
}  // namespace ehtm
