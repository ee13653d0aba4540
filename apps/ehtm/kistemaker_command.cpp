// `ehtm kistemaker`: the whole study of the paper's section 3.2
// (experiment/kistemaker_study.h).

#include <cstdio>
#include <memory>
#include <string>

#include "ehtm/commands.h"
#include "ehtm/options.h"
#include "experiment/kistemaker_study.h"

namespace ehtm::cli {

namespace {
struct KistemakerOptions {
  std::string out{"results/kistemaker"};
  KistemakerInputs inputs;
  std::string reference, write_reference;
  bool quiet{false};
  KistemakerStudyOptions study;
};
}  // namespace

void addKistemakerInputOptions(CLI::App* cmd, KistemakerInputs* inputs) {
  cmd->add_option("--protocol", inputs->protocol, "study protocol (JSON)")
      ->capture_default_str();
  cmd->add_option("--female-model,--source-model", inputs->source_model,
                  "source arm (optimised)")
      ->capture_default_str();
  cmd->add_option("--male-model,--target-model", inputs->target_model,
                  "target arm (transferred to)")
      ->capture_default_str();
}

void addKistemakerCommand(CLI::App& app) {
  auto o = std::make_shared<KistemakerOptions>();
  CLI::App* cmd = app.add_subcommand(
      "kistemaker",
      "The fast elbow movements of Kistemaker et al. (2006), end to end: optimise the "
      "source arm's equilibria, transfer them to the target arm, simulate each "
      "controller "
      "on both, score them against the reference (MSE, peak velocity, settling time) "
      "beside "
      "the paper's values. Writes table.md, table.csv, report.html, "
      "<arm>_<controller>.csv/.sto, the "
      "equilibrium files (reused by the next run) and reference.csv into --out.");
  cmd->add_option("--out", o->out, "output folder")->capture_default_str();
  addKistemakerInputOptions(cmd, &o->inputs);
  cmd->add_option(
      "--reference", o->reference,
      "measured reference trajectory, CSV with t [s], angle_deg (replaces the "
      "reconstruction)");
  cmd->add_option(
      "--write-reference", o->write_reference,
      "only write the protocol's reconstructed reference to this CSV and stop");
  cmd->add_flag("--reoptimise", o->study.reoptimise,
                "optimise again even if the equilibrium files exist");
  cmd->add_option("--threads", o->study.threads, "threads for the optimisation")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_flag("--quiet", o->quiet, "no progress display");
  cmd->callback([o] {
    const KistemakerProtocol p = readKistemakerProtocol(o->inputs.protocol);
    if (!o->write_reference.empty()) {
      writeReferenceCsv(referenceSignal(p), o->write_reference);
      std::printf("wrote %s\n", o->write_reference.c_str());
      return;
    }
    const ArmModel source = readArmModel(o->inputs.source_model);
    const ArmModel target = readArmModel(o->inputs.target_model);
    KistemakerStudyOptions study = o->study;
    study.out_dir = o->out;
    if (!o->reference.empty()) {
      study.reference = readReferenceCsv(o->reference);
      study.reference_name = o->reference;
    }
    study.progress = progressPrinter(o->quiet);
    std::printf("%s", runKistemakerStudy(p, source, target, study).markdown.c_str());
  });
}

}  // namespace ehtm::cli
