#include "experiment/isometric_study.h"

#include <cmath>

#include "arm/arm_system.h"

namespace ehtm {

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
  run.stats = arm.run(arm.initialState(st.angle_deg * M_PI / 180), st.integrator,
                      st.end_s, st.dt_out_s, [&](const SimTK::State& s) {
                        run.reaction_torque_N_m.t.push_back(s.getTime());
                        run.reaction_torque_N_m.value.push_back(arm.lockTorque(s));
                      });
  run.calm = calmMeasures(run.reaction_torque_N_m, st.ramp_start_s, st.ramp_end_s, 0.1);
  return run;
}

}  // namespace ehtm
