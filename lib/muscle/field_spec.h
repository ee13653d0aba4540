#pragma once
// The allowed range of each numeric parameter field, in one table shared by
// validation and by the file reader, so both say the same thing.

#include <limits>
#include <string>
#include <vector>

#include "muscle/muscle_parameters.h"

namespace ehtm {

template <class Struct>
struct FieldSpec {
  const char* name;
  double Struct::*member;
  double lower;
  bool lower_open;  ///< true: lower bound excluded
  double upper;
  bool upper_open;  ///< true: upper bound excluded

  bool contains(double value) const {
    if (!(value == value)) return false;  // NaN
    const bool above = lower_open ? value > lower : value >= lower;
    const bool below = upper_open ? value < upper : value <= upper;
    return above && below;
  }
  /// e.g. "(0, inf)" or "[0, 1]".
  std::string rangeText() const;
};

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Fields of MuscleParameters, in the file format's order.
const std::vector<FieldSpec<MuscleParameters>>& muscleFieldSpecs();

/// Fields of ActivationParameters that `model` uses (the others are ignored by it).
std::vector<FieldSpec<ActivationParameters>> activationFieldSpecs(ActivationModel model);

}  // namespace ehtm
