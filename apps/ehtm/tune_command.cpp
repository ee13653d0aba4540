// `ehtm tune`: controller tuning on the Kistemaker study (experiment/tuning.h).

#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ehtm/commands.h"
#include "ehtm/options.h"
#include "experiment/tuning.h"

namespace ehtm::cli {

namespace {
struct TuneOptions {
  std::string out{"results/tuning"};
  std::string protocol{"experiments/kistemaker2006/tuning_start.json"};
  std::string source_model{"models/viva_female_arm.json"};
  std::string target_model{"models/thums_v3_male_arm.json"};
  std::string reference;
  bool quiet{false};
  TuningOptions tuning;
  std::vector<std::function<void(KistemakerProtocol&)>> overrides;
};
}  // namespace

void addTuneCommand(CLI::App& app) {
  auto o = std::make_shared<TuneOptions>();
  CLI::App* cmd = app.add_subcommand(
      "tune",
      "Controller tuning: the gains (per muscle group), lambda shift and intermittent "
      "pieces of the Kistemaker study's rows that minimise the MSE against the reference "
      "on the source arm (NLopt, derivative free, rows in parallel, seeded), then the "
      "same rows on the target arm with no optimiser run there. Writes tuning.md, "
      "tuning.csv and tuned_protocol.json (for ehtm kistemaker --protocol) into --out.");
  cmd->add_option("--out", o->out, "output folder (also the equilibrium cache)")
      ->capture_default_str();
  cmd->add_option("--protocol", o->protocol,
                  "Kistemaker protocol (JSON), its rows the start")
      ->capture_default_str();
  cmd->add_option("--female-model,--source-model", o->source_model, "arm tuned on")
      ->capture_default_str();
  cmd->add_option("--male-model,--target-model", o->target_model, "arm transferred to")
      ->capture_default_str();
  cmd->add_option("--reference", o->reference,
                  "measured reference trajectory, CSV with t [s], angle_deg");
  const auto& tuning = tuningTable();
  for (const auto& [option, field] : {std::pair{"--rows", "rows"},
                                      {"--algorithm", "algorithm"},
                                      {"--max-evaluations", "max_evaluations"},
                                      {"--starts", "starts"},
                                      {"--seed", "seed"}}) {
    auto apply = addFieldOverride(cmd, option, tuning, field);
    o->overrides.push_back([apply](KistemakerProtocol& p) { apply(p.tuning); });
  }
  o->overrides.push_back(
      addFieldOverride(cmd, "--delay", kistemakerProtocolTable(), "delay_s"));
  cmd->add_flag("--reoptimise", o->tuning.study.reoptimise,
                "optimise the equilibria again even if the cache exists");
  cmd->add_option("--threads", o->tuning.study.threads,
                  "rows and starts tuned in parallel")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_flag("--quiet", o->quiet, "no progress display");
  cmd->callback([o] {
    KistemakerProtocol p = readKistemakerProtocol(o->protocol);
    for (const auto& apply : o->overrides) apply(p);
    const std::string context = o->protocol + " (with the command-line options)";
    p = kistemakerProtocolFromJson(kistemakerProtocolToJson(p), context);
    const ArmModel source = readArmModel(o->source_model);
    const ArmModel target = readArmModel(o->target_model);
    TuningOptions t = o->tuning;
    t.context = context;
    t.study.out_dir = o->out;
    if (!o->reference.empty()) {
      t.study.reference = readReferenceCsv(o->reference);
      t.study.reference_name = o->reference;
    }
    t.study.progress = progressPrinter(o->quiet);
    std::printf("%s", tuneKistemaker(p, source, target, t).markdown.c_str());
  });
}

}  // namespace ehtm::cli
