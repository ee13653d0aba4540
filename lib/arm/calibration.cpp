#include "arm/calibration.h"

#include <cmath>
#include <limits>

#include "arm/elbow_kinematics.h"
#include "arm/torque_angle.h"
#include "common/units.h"
#include "muscle/parallel_elastic_element.h"
#include "muscle/serial_elastic_element.h"

namespace ehtm {

namespace {

// Path lengths without offsets at an angle (q may lie outside the joint range).
double bareLength(const ArmModel& model, int i, double q) {
  ArmModel bare = model;
  bare.muscles = {model.muscles[i]};
  bare.muscles[0].path_length_offset_m = 0.0;
  return ElbowKinematics(bare).path(0, q).length_m;
}

struct Peaks {
  double flexor_deg, extensor_deg;
};

Peaks peaksWith(const ArmModel& model, double theta_c_rad) {
  ArmModel m = model;
  for (std::size_t i = 0; i < m.muscles.size(); ++i) {
    m.muscles[i].path_length_offset_m =
        calibrationOffset(model, static_cast<int>(i), theta_c_rad);
  }
  Peaks p{0, 0};
  double best_f = -1, best_e = -1;
  for (const TorqueAngleRow& r : torqueAngle(m, 30, 150, 1)) {
    if (r.flexor_torque_N_m > best_f)
      best_f = r.flexor_torque_N_m, p.flexor_deg = r.angle_deg;
    if (r.extensor_torque_N_m > best_e)
      best_e = r.extensor_torque_N_m, p.extensor_deg = r.angle_deg;
  }
  return p;
}

}  // namespace

double calibrationOffset(const ArmModel& model, int i, double theta_c_rad) {
  const MuscleModel muscle(model.muscles[i].params);
  const MuscleParameters& p = muscle.params();
  const double F = p.F_max + parallelElasticForce(muscle, p.l_CEopt);
  return p.l_CEopt + serialElasticLengthAtForce(muscle, F) -
         bareLength(model, i, theta_c_rad);
}

CalibrationResult calibratePathOffsets(const ArmModel& model, double target_peak_deg) {
  CalibrationResult r{model, 0, 0, 0, 0};
  double score_f = std::numeric_limits<double>::infinity(), score_e = score_f;
  for (int theta = 40; theta <= 200; ++theta) {
    const Peaks p = peaksWith(model, theta * kRadPerDeg);
    // Primary: distance of the peak from the target; secondary: of theta_c.
    const double tie = 1e-3 * std::fabs(theta - target_peak_deg);
    const double sf = std::fabs(p.flexor_deg - target_peak_deg) + tie;
    const double se = std::fabs(p.extensor_deg - target_peak_deg) + tie;
    if (sf < score_f)
      score_f = sf, r.theta_c_flexor_deg = theta, r.peak_flexor_deg = p.flexor_deg;
    if (se < score_e)
      score_e = se, r.theta_c_extensor_deg = theta, r.peak_extensor_deg = p.extensor_deg;
  }
  for (std::size_t i = 0; i < model.muscles.size(); ++i) {
    const bool flexor = model.muscles[i].function == MuscleFunction::kFlexor;
    const double theta = flexor ? r.theta_c_flexor_deg : r.theta_c_extensor_deg;
    r.model.muscles[i].path_length_offset_m =
        calibrationOffset(model, static_cast<int>(i), theta * kRadPerDeg);
  }
  return r;
}

}  // namespace ehtm
