#include "control/controlled_muscle.h"

#include <cmath>

#include "muscle/activation_dynamics.h"
#include "muscle/hill3_muscle.h"
#include "muscle/serial_elastic_element.h"

namespace ehtm {

bool hasFibreState(MuscleType type) {
  return type == MuscleType::kEhtm;
}

bool hasActivationState(const MuscleModel& muscle) {
  return activationStateCount(muscle.params().activation.model) > 0;
}

FibreSample fibreSample(const MuscleModel& muscle, MuscleType type, double t,
                        const MuscleEvaluation& e) {
  // The Golgi organ senses the force in the tendon: the SEE's of the EHTM (its
  // slope exact: the SEE's stiffness times its lengthening speed), the whole
  // MTU's of the three-element muscle (its tendon is rigid; no slope).
  if (type == MuscleType::kHill3)
    return {t, e.l_CE, e.forces.v_CE, e.forces.F_MTU, std::nan("")};
  const double l_SEE = e.l_MTU - e.l_CE;
  return {t, e.l_CE, e.forces.v_CE, e.forces.F_SEE,
          serialElasticStiffness(muscle, l_SEE) * (e.v_MTU - e.forces.v_CE)};
}

MuscleEvaluation evaluateMuscle(const MuscleModel& muscle, MuscleType type,
                                const ControllerParameters& controller, double t,
                                double t_active, const MuscleHistory& history,
                                double l_MTU, double v_MTU, double fibre_state,
                                double activation_state) {
  const MuscleParameters& p = muscle.params();
  MuscleEvaluation o;
  o.l_MTU = l_MTU;
  o.v_MTU = v_MTU;
  o.l_CE = hasFibreState(type) ? fibre_state * p.l_CEopt : o.l_MTU - p.l_SEE0;
  o.activation_state = hasActivationState(muscle) ? activation_state : p.activation.q;
  o.q = activity(p.activation, o.activation_state, o.l_CE / p.l_CEopt);
  if (type == MuscleType::kEhtm) {
    o.forces = contractionDynamics(muscle, {o.l_CE, o.l_MTU, o.v_MTU, o.q});
  } else {
    // Rigid tendon: no serial elastic or damping element (F_SEE = F_SDE = 0);
    // the MTU pulls with CE + PEE + the parallel damper.
    const Hill3Result h = hill3Forces(muscle, o.l_CE, o.v_MTU, o.q);
    o.forces.v_CE = o.v_MTU;
    o.forces.F_isom = h.F_isom;
    o.forces.F_CE = h.F_CE;
    o.forces.F_PEE = h.F_PEE;
    o.forces.F_SEE = 0.0;
    o.forces.F_SDE = 0.0;
    o.forces.F_MTU = h.F_MTU;
    o.F_parallel_damping = h.F_damp;
  }
  // The present sample the controller reads: l_CE, v_CE and the tendon
  // force; not the force's slope (only the delay line interpolates with it),
  // which would cost a pow per evaluation.
  const FibreSample now{t, o.l_CE, o.forces.v_CE,
                        type == MuscleType::kHill3 ? o.forces.F_MTU : o.forces.F_SEE,
                        std::nan("")};
  o.stim = computeStimulation(controller, t, t_active, history, now, p.l_CEopt, p.F_max);
  if (hasFibreState(type)) o.fibre_state_rate = o.forces.v_CE / p.l_CEopt;
  if (hasActivationState(muscle)) {
    o.activation_state_rate =
        activationStateDerivative(p.activation, o.activation_state, o.stim.total);
  }
  return o;
}

}  // namespace ehtm
