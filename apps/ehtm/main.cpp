// ehtm: the command line of ehtm-arm. One binary, one subcommand per task.

#include <sys/stat.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <exception>
#include <fstream>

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
  if (stats.failed)
    throw SimulationFailed(stats.failure + " (rows up to then are in " + out + ")");
}

void makeFolder(const std::string& dir) {
  ::mkdir(dir.c_str(), 0755);
  if (!std::ifstream(dir + "/.").good())
    throw InputError(dir + ": cannot create the output folder");
}

}  // namespace ehtm::cli

int main(int argc, char** argv) {
  CLI::App app{
      "ehtm-arm: the extended Hill-type muscle (EHTM) with its internal controllers on a "
      "Simbody elbow. SI units throughout (m, s, N, kg, rad; degrees only where a name "
      "says deg)."};
  app.require_subcommand(1);
  ehtm::cli::addMuscleCommand(app);
  ehtm::cli::addArmCommands(app);
  ehtm::cli::addOptimiseCommands(app);
  ehtm::cli::addKistemakerCommand(app);
  ehtm::cli::addStabilityCommands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const ehtm::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const ehtm::cli::SimulationFailed& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
