#pragma once
// Subcommands of the `ehtm` program. Each adds itself to the app and runs
// through the callback it sets; errors are thrown and turned into exit codes
// by main (InputError: 2, a failed simulation: 3, anything else: 1).

#include <CLI/CLI.hpp>
#include <stdexcept>
#include <string>

#include "sim/run_simulation.h"

namespace ehtm::cli {

/// Thrown when a simulation stopped early; what it wrote up to then is kept.
class SimulationFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Prints a run's summary line on stderr and throws SimulationFailed if the
/// run stopped early (naming `out`, which keeps the rows written until then).
void reportRun(const char* command, const SimulationStats& stats, const std::string& out);

/// Creates an output folder (one level) if missing; InputError if it cannot.
void makeFolder(const std::string& dir);

void addMuscleCommand(CLI::App& app);
void addArmCommands(CLI::App& app);
void addOptimiseCommands(CLI::App& app);
void addKistemakerCommand(CLI::App& app);
void addStabilityCommands(CLI::App& app);

}  // namespace ehtm::cli
