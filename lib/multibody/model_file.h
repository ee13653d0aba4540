#pragma once
// A model file of either format as a multibody model: an OpenSim model
// (.osim, model/osim_reader.h) or the elbow format (multibody/elbow_model.h),
// with its muscles' parameters (an OpenSim model's as model/model_muscles.h
// maps them, the elbow format's as it gives them).

#include <string>
#include <vector>

#include "model/multibody_model.h"
#include "muscle/muscle_parameters.h"

namespace ehtm {

/// Whether a path names an OpenSim model: it ends in ".osim".
bool isOsimPath(const std::string& path);

struct ModelFile {
  MultibodyModel model;
  std::vector<MuscleParameters> muscles;  ///< in the model's order
  /// What the OpenSim reader skipped and adjusted (model/osim_reader.h);
  /// empty for the elbow format.
  std::vector<std::string> ignored, adjusted;
};

/// InputError naming the file and the field if it does not read.
ModelFile readModelFile(const std::string& path);

}  // namespace ehtm
