#pragma once
// A multibody model (model/multibody_model.h) as an OpenSim 4.0 model
// document (`ehtm export osim`), written with SimTKcommon's Xml. What an
// OpenSim user gets: the bodies with mass and inertia (the elbow format's
// upper arm is the ground itself: its points and cylinder are the
// ground's, as OpenSim 4 allows); pin and weld joints with their frames, the coordinates
// with range, default, clamping and locking; each muscle as a
// Millard2012EquilibriumMuscle with the EHTM's F_max, l_CEopt and l_SEE0
// (no pennation), its fixed path points, and its wraps as WrapCylinders.
// What it does not carry: the EHTM itself and the controllers (OpenSim's
// muscle is Millard's), a coordinate's soft stop and damping (OpenSim keeps
// them as separate forces), and the path-length offset of the elbow
// format, which OpenSim's paths lack: the tendon slack length is written as
// l_SEE0 - offset, so that OpenSim's fibre sits at the EHTM's length at
// every posture.
//
// The EHTM side goes into the overrides file beside it (MODEL.ehtm.json,
// model/model_muscles.h): every muscle's full EHTM parameters and its
// path-length offset, so that reading the export back gives the same arm.
//
// Cylinders: the elbow format's fixed sense becomes OpenSim's quadrant on
// the cylinder's own x or y axis that the path passes on (osimQuadrant);
// past 180 deg of wrap the two rules differ (docs/opensim.md).

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "model/multibody_model.h"
#include "muscle/muscle_parameters.h"

namespace ehtm {

/// OpenSim's quadrant word for a wrap object ("all", "+x", ...).
std::string osimQuadrantName(const WrapObject& w);

/// The document's text. InputError naming the muscle if l_SEE0 - offset is
/// not positive, or a joint kind, path point or wrap it cannot write.
std::string osimDocument(const MultibodyModel& model,
                         const std::vector<MuscleParameters>& muscles);

/// The overrides file's JSON for the export (every muscle's parameters and
/// path-length offset).
nlohmann::json osimOverrides(const MultibodyModel& model,
                             const std::vector<MuscleParameters>& muscles);

/// Writes MODEL.osim and MODEL.ehtm.json beside it (each under a temporary
/// name, renamed when complete).
void writeOsimModel(const MultibodyModel& model,
                    const std::vector<MuscleParameters>& muscles,
                    const std::string& path);

}  // namespace ehtm
