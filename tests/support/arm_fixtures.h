#pragma once
// The bundled arms and the small fixture arm, read once per call.

#include "arm/arm_model.h"
#include "test_support.h"

namespace ehtm::test {

inline ArmModel femaleArm() {
  return readArmModel(sourcePath(kFemaleArm));
}
inline ArmModel maleArm() {
  return readArmModel(sourcePath(kMaleArm));
}
/// BRAC and TRLA of the female arm, frozen in tests/data.
inline ArmModel twoMuscleArm() {
  return readArmModel(dataPath("two_muscle_arm.json"));
}

}  // namespace ehtm::test
