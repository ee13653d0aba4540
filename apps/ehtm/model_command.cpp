// The commands on models over coordinates: `ehtm model MODEL.osim` (what
// ehtm-arm reads from it, or from the elbow format, as Markdown, after
// building its Simbody system) and
// `ehtm geometry` (lengths and moment arms over postures), and `ehtm export
// osim` (a model as an OpenSim 4.0 document, model/osim_writer.h).

#include <cstdio>
#include <memory>

#include "ehtm/commands.h"
#include "ehtm/options.h"
#include "model/model_muscles.h"
#include "model/model_summary.h"
#include "multibody/model_file.h"
#include "multibody/model_geometry.h"
#include "multibody/osim_export.h"
#include "multibody/simbody_model.h"

namespace ehtm::cli {

void addModelCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("model",
                                     "Read an OpenSim model (.osim, 4.x or 3.x format) "
                                     "or the elbow format and print what ehtm-arm makes "
                                     "of it "
                                     "as Markdown: bodies, joints, coordinates, wrap "
                                     "objects, each muscle as an EHTM (with "
                                     "MODEL.ehtm.json's overrides if that file exists), "
                                     "and what was skipped or adjusted.");
  auto path = std::make_shared<std::string>();
  cmd->add_option("MODEL", *path, "the .osim file, or a model in the elbow format")
      ->required();
  cmd->callback([path] {
    const ModelFile read = readModelFile(*path);
    const SimbodyModel system(read.model);  // a model that cannot be built fails here
    for (const std::string& s : read.ignored)
      std::fprintf(stderr, "ehtm model: skipped %s\n", s.c_str());
    for (const std::string& s : read.adjusted)
      std::fprintf(stderr, "ehtm model: adjusted %s\n", s.c_str());
    std::printf(
        "%s", modelSummaryMarkdown(read.model, read.muscles, read.ignored, read.adjusted)
                  .c_str());
  });

  struct GeometryOptions {
    std::string model, postures, out;
  };
  auto g = std::make_shared<GeometryOptions>();
  CLI::App* geo = app.add_subcommand(
      "geometry",
      "Each muscle's l_MTU [m] and moment arms r = -dl_MTU/dq [m] over postures of an "
      "OpenSim model or of the elbow format (its one coordinate: elbow; columns: "
      "docs/opensim.md).");
  geo->add_option("--model", g->model, "the model: an .osim file or the elbow format")
      ->required()
      ->check(CLI::ExistingFile);
  geo->add_option("--at", g->postures,
                  "postures CSV: a column per coordinate, named as in the model, in "
                  "radians or metres; the others at their default")
      ->required()
      ->check(CLI::ExistingFile);
  geo->add_option("--out", g->out, "output CSV file")->required();
  geo->callback([g] {
    const ModelFile read = readModelFile(g->model);
    writeGeometryCsv(read.model, g->postures, g->out);
    std::printf("ehtm geometry: %zu muscles (%s)\n", read.model.muscles.size(),
                g->out.c_str());
  });

  struct ExportOptions {
    std::string model, out;
  };
  auto e = std::make_shared<ExportOptions>();
  CLI::App* exp =
      commandGroup(app, "export", "Write a model or a row for another program");
  CLI::App* ex = exp->add_subcommand(
      "osim",
      "A model (the elbow format) as an OpenSim 4.0 model: bodies with inertia, the "
      "pin joint and its range, every muscle as a Millard2012EquilibriumMuscle with the "
      "EHTM's F_max, l_CEopt and l_SEE0 and its path, the wrap cylinder; and "
      "MODEL.ehtm.json beside it with the EHTM's parameters and path-length offsets "
      "(docs/opensim.md says what OpenSim gets and what it does not).");
  ex->add_option("--model", e->model, "the model file (the elbow format)")
      ->required()
      ->check(CLI::ExistingFile);
  ex->add_option("--out", e->out, "the .osim file to write (MODEL.ehtm.json beside it)")
      ->required();
  ex->callback([e] {
    if (!isOsimPath(e->out))
      throw InputError("--out: '" + e->out + "' must end in .osim");
    const ModelFile read = readModelFile(e->model);
    const SimbodyModel system(read.model);  // a model that cannot be built fails here
    for (const std::string& note : exportOsim(read.model, read.muscles, e->out).notes)
      std::printf("%s\n", note.c_str());
    std::printf("wrote %s and %s\n", e->out.c_str(), muscleOverridesPath(e->out).c_str());
  });
}

}  // namespace ehtm::cli
