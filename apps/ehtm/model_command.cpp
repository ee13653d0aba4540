// `ehtm model MODEL.osim`: what ehtm-arm reads from an OpenSim model, as
// Markdown (bodies, joints, coordinates, wrap objects, the muscles as EHTMs,
// what was skipped or adjusted), after building its Simbody system.

#include <cstdio>
#include <memory>

#include "ehtm/commands.h"
#include "model/model_muscles.h"
#include "model/model_summary.h"
#include "model/osim_reader.h"
#include "multibody/simbody_model.h"

namespace ehtm::cli {

void addModelCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("model",
                                     "Read an OpenSim model (.osim, 4.x or 3.x format) "
                                     "and print what ehtm-arm makes of it "
                                     "as Markdown: bodies, joints, coordinates, wrap "
                                     "objects, each muscle as an EHTM (with "
                                     "MODEL.ehtm.json's overrides if that file exists), "
                                     "and what was skipped or adjusted.");
  auto path = std::make_shared<std::string>();
  cmd->add_option("MODEL", *path, "the .osim file")->required();
  cmd->callback([path] {
    const OsimModel read = readOsim(*path);
    const SimbodyModel system(read.model);  // a model that cannot be built fails here
    const std::vector<MuscleParameters> muscles = ehtmMuscles(read.model, *path);
    for (const std::string& s : read.ignored)
      std::fprintf(stderr, "ehtm model: skipped %s\n", s.c_str());
    for (const std::string& s : read.adjusted)
      std::fprintf(stderr, "ehtm model: adjusted %s\n", s.c_str());
    std::printf("%s", modelSummaryMarkdown(read, muscles).c_str());
  });
}

}  // namespace ehtm::cli
