#include "arm/torque_angle.h"

#include <cmath>

#include "arm/elbow_kinematics.h"
#include "common/units.h"
#include "muscle/hill3_muscle.h"
#include "muscle/initial_equilibrium.h"
#include "muscle/serial_elastic_element.h"

namespace ehtm {

std::vector<TorqueAngleRow> torqueAngle(const ArmModel& model, double from_deg,
                                        double to_deg, double step_deg) {
  const ElbowKinematics kinematics(model);
  std::vector<MuscleModel> active;
  for (const ArmMuscle& m : model.muscles) {
    MuscleParameters p = m.params;
    p.activation.model = ActivationModel::kConstant;
    p.activation.q = 1.0;
    active.emplace_back(p, model.name + ": " + m.id);
  }
  std::vector<TorqueAngleRow> rows;
  const int n = static_cast<int>(std::floor((to_deg - from_deg) / step_deg + 1e-9));
  for (int k = 0; k <= n; ++k) {
    TorqueAngleRow row{from_deg + k * step_deg, {}, {}, {}, 0.0, 0.0};
    const Eigen::Matrix3d R = kinematics.rotation(row.angle_deg * kRadPerDeg);
    for (int i = 0; i < kinematics.muscleCount(); ++i) {
      const PathKinematics path = kinematics.path(i, R);
      const double F =
          restingMuscle(active[i], model.muscles[i].type, path.length_m, 1.0).F_MTU;
      const double r = path.moment_arm_m;
      row.force_N.push_back(F);
      row.moment_arm_m.push_back(r);
      row.torque_N_m.push_back(F * r);
      if (model.muscles[i].function == MuscleFunction::kFlexor) {
        row.flexor_torque_N_m += F * r;
      } else {
        row.extensor_torque_N_m -= F * r;
      }
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace ehtm
