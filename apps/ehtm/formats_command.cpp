// `ehtm formats`: every input format's fields, as Markdown (docs/formats.md's
// "Input formats" section is this output).

#include <cstdio>

#include "ehtm/commands.h"
#include "experiment/formats.h"

namespace ehtm::cli {

void addFormatsCommand(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "formats",
      "Print every input format (muscle, arm model, protocol, controller, integrator, "
      "Kistemaker protocol, equilibrium file, command settings) as Markdown tables: each "
      "field's type, unit, default, allowed range and meaning.");
  cmd->callback([] { std::printf("%s", allFormatsMarkdown().c_str()); });
}

}  // namespace ehtm::cli
