#pragma once
// A model read from a file, as Markdown: its bodies, joints, coordinates,
// wrap objects and muscles (with the EHTM each becomes), and what the reader
// skipped or adjusted. `ehtm model` prints it.

#include <string>
#include <vector>

#include "model/osim_reader.h"
#include "muscle/muscle_parameters.h"

namespace ehtm {

std::string modelSummaryMarkdown(const OsimModel& read,
                                 const std::vector<MuscleParameters>& muscles);

}  // namespace ehtm
