#pragma once
// Subcommands of the `ehtm` program. Each declares its options (most bound to
// a library table, ehtm/options.h), calls the library and prints; errors are
// thrown and turned into exit codes by main (InputError and command-line
// errors: 2, SimulationError: 3, anything else: 1).

#include <CLI/CLI.hpp>
#include <string>

#include "common/simulation_error.h"
#include "sim/run_simulation.h"

namespace ehtm::cli {

/// Prints a run's summary line on stderr and throws SimulationError if the
/// run stopped early (naming `out`, which keeps the rows written until then).
void reportRun(const char* command, const SimulationStats& stats, const std::string& out);

/// The Kistemaker study's inputs, with the bundled ones as defaults (the
/// study and its report name them alike).
struct KistemakerInputs {
  std::string protocol{"experiments/kistemaker2006/protocol.json"};
  std::string source_model{"models/viva_female_arm.json"};
  std::string target_model{"models/thums_v3_male_arm.json"};
};
void addKistemakerInputOptions(CLI::App* cmd, KistemakerInputs* inputs);

void addMuscleCommand(CLI::App& app);
void addArmCommands(CLI::App& app);
void addCalibrateCommand(CLI::App& app);
void addOptimiseCommand(CLI::App& app);
void addTransferCommand(CLI::App& app);
void addKistemakerCommand(CLI::App& app);
void addTuneCommand(CLI::App& app);
void addStabilityCommands(CLI::App& app);
void addFormatsCommand(CLI::App& app);
void addLsDynaCommands(CLI::App& app);  ///< export lsdyna, import lsdyna
void addReportCommand(CLI::App& app);
void addReachCommand(CLI::App& app);  ///< ehtm reach
void addModelCommand(CLI::App& app);  ///< ehtm model MODEL.osim

}  // namespace ehtm::cli
