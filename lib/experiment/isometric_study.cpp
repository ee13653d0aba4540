#include "experiment/isometric_study.h"

#include <cmath>

#include "arm/arm_system.h"

namespace ehtm {

double lockNaturalFrequencyHz(const ArmModel& model, const JointLock& lock) {
  const ForearmSegment& f = model.forearm;
  const Vec3d& n = model.elbow.axis;  // unit
  Vec3d r;                            // joint centre to centre of mass
  for (int i = 0; i < 3; ++i) r[i] = f.com_m[i] - model.elbow.location_m[i];
  // I = n . (I_com + m (|r|^2 1 - r r^T)) n (parallel axis theorem).
  double r2 = 0, rn = 0, nIn = 0;
  for (int i = 0; i < 3; ++i) {
    r2 += r[i] * r[i];
    rn += r[i] * n[i];
    for (int j = 0; j < 3; ++j) nIn += n[i] * f.inertia_about_com_kg_m2[i][j] * n[j];
  }
  const double I = nIn + f.mass_kg * (r2 - rn * rn);
  return std::sqrt(lock.stiffness_N_m_per_rad / I) / (2 * M_PI);
}

IsometricRun runIsometric(const ArmModel& model_in, const std::string& muscle_type,
                          const IsometricSettings& st) {
  ArmModel model = model_in;
  std::vector<PiecewiseLinear> stim;
  for (ArmMuscle& m : model.muscles) {
    m.type = muscle_type;
    stim.push_back(
        m.function == MuscleFunction::kExtensor
            ? PiecewiseLinear({{0, 0}, {st.ramp_start_s, 0}, {st.ramp_end_s, 1}}, "ramp")
            : PiecewiseLinear::constant(0.0));
  }
  ArmSetup setup = ArmSystem::openLoop(stim);
  setup.gravity = false;
  setup.joint_lock = st.lock;
  setup.joint_lock.angle_rad = st.angle_deg * M_PI / 180;
  const ArmSystem arm(model, setup);
  IsometricRun run;
  run.stats = arm.run(
      arm.initialState(st.angle_deg * M_PI / 180), st.integrator, st.end_s, st.dt_out_s,
      [&](const SimTK::State& s) {
        run.reaction_torque_N_m.t.push_back(s.getTime());
        run.reaction_torque_N_m.value.push_back(arm.lockTorque(s));
      },
      SimTK::Stage::Velocity);  // the lock's torque reads q and u
  run.calm = calmMeasures(run.reaction_torque_N_m, st.ramp_start_s, st.ramp_end_s, 0.1);
  return run;
}

}  // namespace ehtm
