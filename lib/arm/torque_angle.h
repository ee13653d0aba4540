#pragma once
// The isometric torque-angle relation of an arm: at each elbow angle, every
// muscle fully active (q = 1) with its fibre in force equilibrium
// (initial_equilibrium.h; a three-element muscle's fibre follows its rigid
// tendon), its MTU force, its moment arm from the forces its
// path applies, and its elbow torque; summed over flexors and extensors
// (extensor torque reported as a positive magnitude).

#include <vector>

#include "arm/arm_model.h"

namespace ehtm {

struct TorqueAngleRow {
  double angle_deg;
  std::vector<double> force_N, moment_arm_m, torque_N_m;  ///< per muscle
  double flexor_torque_N_m, extensor_torque_N_m;
};

/// The angles of `ehtm torque-angle` [deg].
struct TorqueAngleRange {
  double from_deg{0.0}, to_deg{150.0}, step_deg{5.0};
};

std::vector<TorqueAngleRow> torqueAngle(const ArmModel& model, double from_deg,
                                        double to_deg, double step_deg);

}  // namespace ehtm
