#pragma once
// A model's muscles as EHTMs. Each takes F_max, l_CEopt and l_SEE0 from its
// source (OpenSim's max_isometric_force, optimal_fiber_length and
// tendon_slack_length) and every other parameter from the muscle format's
// defaults (the paper's Table 1, the non-specific parameters of Bayer et al.
// 2017 that both bundled arms use; muscle/muscle_file.h), unless an
// overrides file says otherwise. What the mapping drops: the pennation angle
// (the EHTM's fibre acts along the tendon), the source's tendon and
// force-length curves and its activation time constants.
//
// The overrides file sits beside the model, MODEL.ehtm.json for MODEL.osim:
//   {"defaults": {<muscle fields>}, "muscles": {"<name>": {<muscle fields>}},
//    "paths": {"<name>": {"path_length_offset_m": x}}}
// fields as in the muscle format; a muscle's own fields win over the
// defaults, which win over the source's three.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "model/multibody_model.h"
#include "muscle/muscle_parameters.h"

namespace ehtm {

/// The overrides file's path for a model file: MODEL.ehtm.json.
std::string muscleOverridesPath(const std::string& model_path);

/// Each model muscle as an EHTM, in the model's order; `overrides` is the
/// overrides file's JSON (null: none), `context` names it in errors (a
/// muscle it names that the model lacks, a field out of range).
std::vector<MuscleParameters> ehtmMuscles(const MultibodyModel& model,
                                          const nlohmann::json& overrides,
                                          const std::string& context);

/// The overrides file's `paths`: {"<name>": {"path_length_offset_m": x}},
/// each muscle's offset added to its path's length (the elbow format's
/// calibration, which OpenSim's paths lack; `ehtm export osim` writes it).
/// InputError naming `context`, the muscle and the field.
inline constexpr double kMaxPathLengthOffset_m = 1.0;
void applyPathOverrides(MultibodyModel& model, const nlohmann::json& overrides,
                        const std::string& context);

/// The same, reading the overrides file beside `model_path` if it exists.
std::vector<MuscleParameters> ehtmMuscles(const MultibodyModel& model,
                                          const std::string& model_path);

}  // namespace ehtm
