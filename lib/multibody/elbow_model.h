#pragma once
// The elbow format (arm/arm_model.h) as a multibody model: the upper arm is
// the ground, the forearm one body on the pin joint "elbow" about the
// elbow's axis through its centre (q = 0 at full extension, + flexion),
// with the joint's range, stop and damping; each muscle keeps its id, type,
// path points (on "ground" or "forearm") and path-length offset, and its
// wrapping cylinder becomes an infinitely long WrapCylinder, going the way
// the model says, over each segment that crosses the elbow. Simbody built
// from it (simbody_model.h, model_path.h) moves as the elbow's own system
// does (arm/arm_system.h), which stays the elbow's fast path: one pin on a
// fixed upper arm lets the direct right-hand side skip Simbody's stages.

#include <vector>

#include "arm/arm_model.h"
#include "model/multibody_model.h"
#include "muscle/muscle_parameters.h"

namespace ehtm {

MultibodyModel multibodyModel(const ArmModel& arm);

/// Each muscle's parameters, in the model's order.
std::vector<MuscleParameters> muscleParameters(const ArmModel& arm);

}  // namespace ehtm
