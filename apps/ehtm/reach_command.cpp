// `ehtm reach`: a read model between postures under each controller row
// (experiment/reach_study.h).

#include <cstdio>
#include <memory>
#include <string>

#include "ehtm/commands.h"
#include "ehtm/options.h"
#include "experiment/reach_study.h"

namespace ehtm::cli {

namespace {
struct ReachCommandOptions {
  std::string model{"models/opensim/arm26.osim"};
  std::string protocol{"experiments/arm26/reach.json"};
  std::string out{"arm26_reach"};
  std::string eps;
  ReachOptions study;
};
}  // namespace

void addReachCommand(CLI::App& app) {
  auto o = std::make_shared<ReachCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "reach",
      "Movements of a read model (.osim or the elbow format) between postures under "
      "the muscles' own controllers: the postures' equilibria, then each controller "
      "row from rest at the first posture, every free coordinate scored against a "
      "minimum-jerk reference. Writes eps.json, reference.csv, <row>.csv/.mot, "
      "table.md, table.csv and report.html into --out.");
  cmd->add_option("--model", o->model, "model file")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  cmd->add_option("--protocol", o->protocol, "reach protocol (JSON)")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "output folder")->capture_default_str();
  cmd->add_option("--eps", o->eps,
                  "equilibrium file of the model's postures to use instead of optimising")
      ->check(CLI::ExistingFile);
  cmd->add_option("--threads", o->study.threads, "postures and rows run in parallel")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_flag("--quiet", o->study.quiet, "no progress display");
  cmd->callback([o] {
    const ModelFile model = readModelFile(o->model);
    const ReachProtocol p = readReachProtocol(o->protocol);
    ReachOptions study = o->study;
    study.out_dir = o->out;
    if (!o->eps.empty()) study.equilibria = readEpsFile(o->eps, model.model);
    const ReachResult r = runReachStudy(model, p, study);
    std::printf("%s\n", r.markdown.c_str());
    std::printf("%zu rows in %.2f s wall (equilibria %.2f s); wrote %s\n", r.rows.size(),
                r.wall_time_s, r.equilibria_wall_s, o->out.c_str());
  });
}

}  // namespace ehtm::cli
