// ehtm: the command line of ehtm-arm. One binary, one subcommand per task.
// Exit codes: 0 done, 1 an internal error (a bug), 2 bad input (a file, an
// option), 3 a simulation that failed part way (what it wrote is kept).

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>

#include "common/input_error.h"
#include "ehtm/commands.h"

namespace ehtm::cli {

void reportRun(const char* command, const SimulationStats& stats,
               const std::string& out) {
  std::fprintf(stderr,
               "%s: simulated %.4g s in %.4g s wall (%.0fx real time), %ld steps, %ld "
               "realizations, wrote %s\n",
               command, stats.simulated_time_s, stats.wall_time_s,
               stats.simulated_time_s / std::max(stats.wall_time_s, 1e-9), stats.steps,
               stats.realizations, out.c_str());
  if (stats.failed) {
    throw SimulationError(stats.failure + " (rows up to then are in " + out + ")",
                          stats.simulated_time_s);
  }
}

}  // namespace ehtm::cli

int main(int argc, char** argv) {
  CLI::App app{
      "ehtm-arm: the extended Hill-type muscle (EHTM) with its internal controllers on a "
      "Simbody elbow. SI units throughout (m, s, N, kg, rad; degrees only where a name "
      "says deg). Exit codes: 0 done, 1 internal error, 2 bad input, 3 a simulation "
      "failed part way."};
  app.require_subcommand(1);
  ehtm::cli::addMuscleCommand(app);
  ehtm::cli::addArmCommands(app);
  ehtm::cli::addCalibrateCommand(app);
  ehtm::cli::addOptimiseCommand(app);
  ehtm::cli::addTransferCommand(app);
  ehtm::cli::addKistemakerCommand(app);
  ehtm::cli::addReachCommand(app);
  ehtm::cli::addTuneCommand(app);
  ehtm::cli::addStabilityCommands(app);
  ehtm::cli::addFormatsCommand(app);
  ehtm::cli::addLsDynaCommands(app);
  ehtm::cli::addReportCommand(app);
  ehtm::cli::addModelCommand(app);
  // CLI11 reports an unknown command as "A subcommand is required": name it.
  if (argc > 1 && argv[1][0] != '-') {
    std::string names;
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands({})) {
      known = known || sub->get_name() == argv[1];
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      std::fprintf(stderr, "error: unknown command '%s' (commands: %s; ehtm --help)\n",
                   argv[1], names.c_str());
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "error: %s (ehtm %s --help)\n", e.what(),
                 argc > 1 ? argv[1] : "");
    return 2;
  } catch (const ehtm::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const ehtm::SimulationError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
