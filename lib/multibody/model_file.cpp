#include "multibody/model_file.h"

#include "model/model_muscles.h"
#include "model/osim_reader.h"
#include "multibody/elbow_model.h"

namespace ehtm {

bool isOsimPath(const std::string& path) {
  return path.size() > 5 && path.compare(path.size() - 5, 5, ".osim") == 0;
}

ModelFile readModelFile(const std::string& path) {
  if (isOsimPath(path)) {
    OsimModel read = readOsim(path);
    std::vector<MuscleParameters> muscles = ehtmMuscles(read.model, path);
    return {std::move(read.model), std::move(muscles), std::move(read.ignored),
            std::move(read.adjusted)};
  }
  const ArmModel arm = readArmModel(path);
  return {multibodyModel(arm), muscleParameters(arm), {}, {}};
}

}  // namespace ehtm
