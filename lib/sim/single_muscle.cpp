#include "sim/single_muscle.h"

#include <cmath>
#include <memory>
#include <stdexcept>

#include "common/input_error.h"
#include "sim/ehtm_muscle_force.h"
#include "sim/prescribed_length_path.h"
#include "sim/schedule_clock.h"

namespace ehtm {

const char* singleMuscleCsvHeader() {
  return "t,stim,q,l_CE,v_CE,l_MTU,v_MTU,F_MTU,F_CE,F_PEE,F_SEE,F_SDE";
}

SimulationStats runSingleMuscle(const MuscleParameters& params,
                                const SingleMuscleProtocol& protocol,
                                const std::function<void(const SingleMuscleRow&)>& row) {
  if (!(protocol.duration_s > 0.0 && std::isfinite(protocol.duration_s))) {
    throw outOfRange("protocol", "duration", protocol.duration_s, "(0, inf) s");
  }
  if (!(protocol.dt_out_s > 0.0 && protocol.dt_out_s <= protocol.duration_s)) {
    throw outOfRange("protocol", "dt_out", protocol.dt_out_s, "(0, duration] s");
  }
  if (!(protocol.l_MTU_m.minValue() > 0.0)) {
    throw outOfRange("protocol", "lmtu", protocol.l_MTU_m.minValue(), "(0, inf) m");
  }
  validate(protocol.integrator, "protocol");

  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  forces.setNumberOfThreads(1);
  ScheduleClock clock(forces);
  const EhtmMuscleForce& muscle = EhtmMuscleForce::add(
      forces, "muscle", MuscleModel(params),
      std::make_unique<PrescribedLengthPath>(protocol.l_MTU_m, clock),
      [&] {
        ControllerParameters alpha;
        alpha.stim_open = protocol.stim;
        return alpha;
      }(),
      clock);

  SimTK::State state = system.realizeTopology();
  state.setTime(0.0);
  clock.setActiveTime(state, 0.0);
  system.realize(state, SimTK::Stage::Position);
  muscle.equilibrateFibre(state);

  return runSimulation(
      system, state, clock, protocol.integrator, protocol.duration_s, protocol.dt_out_s,
      [&](const SimTK::State& s) {
        const MuscleOutputs& o = muscle.outputs(s);
        const ContractionResult& f = o.forces;
        const SingleMuscleRow r{s.getTime(), o.stim.total, o.q,     o.l_CE,
                                f.v_CE,      o.l_MTU,      o.v_MTU, f.F_MTU,
                                f.F_CE,      f.F_PEE,      f.F_SEE, f.F_SDE};
        for (double v : {r.stim, r.q, r.l_CE, r.v_CE, r.F_MTU, r.F_CE, r.F_SDE}) {
          if (!std::isfinite(v))
            throw std::runtime_error("a muscle output is not finite");
        }
        row(r);
      });
}

}  // namespace ehtm
