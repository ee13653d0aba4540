#include "experiment/reflex_study.h"

#include <cmath>

#include "arm/arm_system.h"

namespace ehtm {

ReflexRun runReflex(const ArmModel& model, double omega, const ReflexSettings& st) {
  ArmSetup setup;
  for (const ArmMuscle& m : model.muscles) {
    ControllerParameters c;  // alpha, STIM 0: passive
    if (omega >= 0 && m.function == MuscleFunction::kFlexor) {
      c.type = ControllerType::kReflex;
      c.omega = omega;
      c.t_contr_s = st.release_s;
      c.tau_s = st.tau_s;
      c.reflex_hold_while_stretched = st.hold_while_stretched;
    }
    setup.controllers.push_back(c);
  }
  setup.support.enabled = true;
  setup.support.angle_rad = st.support_angle_deg * M_PI / 180;
  setup.support.release_s = st.release_s;
  const ArmSystem arm(model, setup);
  ReflexRun run;
  run.omega = omega;
  bool falling = false;
  run.stats = arm.run(arm.initialState(st.support_angle_deg * M_PI / 180), st.integrator,
                      st.end_s, st.dt_out_s, [&](const SimTK::State& s) {
                        const double angle = arm.angle(s) * 180 / M_PI;
                        run.angle_deg.t.push_back(s.getTime());
                        run.angle_deg.value.push_back(angle);
                        std::vector<double> stim, q;
                        for (int i = 0; i < arm.muscleCount(); ++i) {
                          const MuscleOutputs& o = arm.muscle(i).outputs(s);
                          stim.push_back(o.stim.total);
                          q.push_back(o.q);
                          if (o.stim.reflex > 0 && run.first_fire_s < 0)
                            run.first_fire_s = s.getTime();
                        }
                        run.stim.push_back(stim);
                        run.q.push_back(q);
                        if (s.getTime() >= st.release_s) {
                          const double drop = st.support_angle_deg - angle;
                          const double speed = arm.angularSpeed(s);
                          if (run.fall_time_s < 0 && falling && speed >= 0) {
                            run.fall_time_s = s.getTime();
                            run.fall_deg = drop;
                          }
                          falling = falling || speed < -1e-3;
                          if (drop > run.largest_drop_deg) {
                            run.largest_drop_deg = drop;
                            run.drop_time_s = s.getTime();
                          }
                        }
                      });
  return run;
}

}  // namespace ehtm
