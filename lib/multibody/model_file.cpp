#include "multibody/model_file.h"

#include <filesystem>

#include "common/field_table.h"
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
    const std::string overrides = muscleOverridesPath(path);
    std::error_code ec;
    if (std::filesystem::exists(overrides, ec))
      applyPathOverrides(read.model, readJsonFile(overrides), overrides);
    return {std::move(read.model), std::move(muscles), std::move(read.ignored),
            std::move(read.adjusted)};
  }
  const ArmModel arm = readArmModel(path);
  return {multibodyModel(arm), muscleParameters(arm), {}, {}};
}

}  // namespace ehtm
