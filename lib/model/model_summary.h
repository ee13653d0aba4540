#pragma once
// A model read from a file, as Markdown: its bodies, joints, coordinates,
// wrap objects and muscles (with the EHTM each becomes), and what the reader
// skipped or adjusted. `ehtm model` prints it.

#include <string>
#include <vector>

#include "model/multibody_model.h"
#include "muscle/muscle_parameters.h"

namespace ehtm {

/// `ignored` and `adjusted`: what the reader skipped and changed.
std::string modelSummaryMarkdown(const MultibodyModel& m,
                                 const std::vector<MuscleParameters>& muscles,
                                 const std::vector<std::string>& ignored,
                                 const std::vector<std::string>& adjusted);

}  // namespace ehtm
