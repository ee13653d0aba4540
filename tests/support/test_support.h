#pragma once
// Shared test fixtures: paths into the source tree and tests/data, the
// bundled arms, and helpers for error messages. Fixtures that must not move
// when the bundled models are recalibrated are the small files in tests/data.

#include <gtest/gtest.h>

#include <cstdint>
#include <initializer_list>
#include <string>

#include "common/input_error.h"

namespace ehtm::test {

/// A path below the source tree's root, e.g. "models/viva_female_arm.json".
inline std::string sourcePath(const std::string& relative) {
  return std::string(EHTM_SOURCE_DIR) + "/" + relative;
}
/// A fixture of tests/data.
inline std::string dataPath(const std::string& name) {
  return sourcePath("tests/data/" + name);
}
inline std::string tempPath(const std::string& name) {
  return testing::TempDir() + "/" + name;
}

inline const std::string kFemaleArm = "models/viva_female_arm.json";
inline const std::string kMaleArm = "models/thums_v3_male_arm.json";
inline const std::string kKistemakerProtocol = "experiments/kistemaker2006/protocol.json";

/// The message of the InputError that `f` throws; "" if it throws none.
template <class F>
std::string inputErrorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

/// Whether `text` holds every one of `parts` (a message names all it must).
inline testing::AssertionResult containsAll(const std::string& text,
                                            std::initializer_list<std::string> parts) {
  for (const std::string& p : parts) {
    if (text.find(p) == std::string::npos)
      return testing::AssertionFailure() << "'" << p << "' is not in: " << text;
  }
  return testing::AssertionSuccess();
}

/// A seeded stream of pseudo-random numbers (Knuth's 64-bit LCG), the same
/// on every machine: uniform(lo, hi) draws from [lo, hi), bits() the raw word.
class Random {
 public:
  explicit Random(std::uint64_t seed) : x_(seed) {}
  std::uint64_t bits() {
    return x_ = x_ * 6364136223846793005ULL + 1442695040888963407ULL;
  }
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(bits() >> 11) / 9007199254740992.0;
  }

 private:
  std::uint64_t x_;
};

}  // namespace ehtm::test
