#pragma once
// The calibration of the path-length offsets (models/README.md). The paper
// tuned l_SEE0 so that each arm's maximum isometric torque peaks near 90 deg
// for flexors and extensors (appendix D.2); here Tables 5/6 stay as printed
// and each muscle's constant path-length offset is chosen instead:
//   within a functional group, every muscle's offset puts its fully active
//   fibre (q = 1) in force equilibrium exactly at l_CEopt at one calibration
//   angle theta_c:  l_MTU(theta_c) = l_CEopt + l_SEE(F_max + F_PEE(l_CEopt));
//   theta_c (1 deg grid, 40-200 deg; it is a parameter of the rule, not a
//   posture) is the one whose summed group torque (torque_angle.h, 1 deg grid
//   over 30-150 deg) peaks closest to the target; ties go to the theta_c
//   nearest the target.

#include "arm/arm_model.h"

namespace ehtm {

struct CalibrationResult {
  ArmModel model;  ///< with the offsets set
  double theta_c_flexor_deg, theta_c_extensor_deg;
  double peak_flexor_deg, peak_extensor_deg;
};

/// The offset that puts muscle i's fully active fibre at l_CEopt at theta_c.
double calibrationOffset(const ArmModel& model, int i, double theta_c_rad);

CalibrationResult calibratePathOffsets(const ArmModel& model,
                                       double target_peak_deg = 90.0);

}  // namespace ehtm
