#pragma once
// A model ready for OpenSim (`ehtm export osim`, model/osim_writer.h): each
// cylinder that wraps the elbow format's way, in a fixed sense about its
// axis, gets instead the OpenSim quadrant (+x, -x, +y or -y of its frame)
// that gives every muscle over it the same length at kExportSamples
// postures along each free coordinate's range (the others at their
// defaults), to kExportLengthTolerance_m. OpenSim's shorter way flips a
// path that wraps past 180 deg (the triceps of both bundled arms past
// 147 deg of flexion); a quadrant on the side the path passes keeps it.

#include <string>
#include <vector>

#include "model/multibody_model.h"
#include "muscle/muscle_parameters.h"

namespace ehtm {

inline constexpr int kExportSamples = 301;
inline constexpr double kExportLengthTolerance_m = 1e-9;

struct OsimExport {
  MultibodyModel model;            ///< every cylinder as OpenSim wraps it
  std::vector<std::string> notes;  ///< each cylinder's quadrant, and why
};

/// InputError naming the cylinder if no quadrant keeps its muscles' lengths.
OsimExport osimExportModel(const MultibodyModel& model);

/// osimExportModel, then MODEL.osim and MODEL.ehtm.json (model/osim_writer.h).
OsimExport exportOsim(const MultibodyModel& model,
                      const std::vector<MuscleParameters>& muscles,
                      const std::string& path);

}  // namespace ehtm
