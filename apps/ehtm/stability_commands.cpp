// `ehtm isometric` and `ehtm reflex`: the paper's sections 3.3 and 4.2 on the arm
// (experiment/isometric_study.h, experiment/reflex_study.h).

#include <cstdio>
#include <memory>
#include <string>

#include "ehtm/commands.h"
#include "ehtm/options.h"
#include "experiment/isometric_study.h"
#include "experiment/reflex_study.h"

namespace ehtm::cli {

namespace {
struct StabilityOptions {
  std::string model, out;
  IsometricSettings isometric;
  ReflexSettings reflex;
};

void addModelAndOut(CLI::App* cmd, StabilityOptions& o, const char* default_out) {
  cmd->add_option("--model", o.model, "arm model file (JSON)")
      ->required()
      ->check(CLI::ExistingFile);
  o.out = default_out;
  cmd->add_option("--out", o.out, "output folder")->capture_default_str();
}
}  // namespace

void addStabilityCommands(CLI::App& app) {
  auto iso = std::make_shared<StabilityOptions>();
  CLI::App* cmd = app.add_subcommand(
      "isometric",
      "Isometric stability (paper Fig. 15): the elbow held by a stiff joint lock, the "
      "extensors' STIM ramped 0 -> 1; once with EHTM muscles, once with the "
      "three-element "
      "Hill baseline. Writes the joint reaction torque [N m] over time and the measures "
      "of "
      "calm (plateau, overshoot, ripple, ringing, dominant frequency).");
  addModelAndOut(cmd, *iso, "results/isometric");
  addFieldOption(cmd, "--lock-stiffness", isometricTable(), "lock_stiffness_N_m_per_rad",
                 iso->isometric);
  addFieldOption(cmd, "--lock-damping", isometricTable(), "lock_damping_N_m_s_per_rad",
                 iso->isometric);
  addFieldOption(cmd, "--integrator", integratorTable(), "name",
                 iso->isometric.integrator);
  addFieldOption(cmd, "--accuracy", integratorTable(), "accuracy",
                 iso->isometric.integrator);
  addFieldOption(cmd, "--fixed-step", integratorTable(), "fixed_step_s",
                 iso->isometric.integrator);
  cmd->callback([iso] {
    validate(iso->isometric.integrator,
             "command line (--integrator, --accuracy, --fixed-step)");
    const ArmModel model = readArmModel(iso->model);
    std::printf("%s",
                runIsometricStudy(model, iso->isometric, iso->out).markdown.c_str());
  });

  auto rf = std::make_shared<StabilityOptions>();
  CLI::App* rcmd = app.add_subcommand("reflex",
                                      "Stretch reflex (paper Fig. 14) on the arm: the "
                                      "forearm rests on a support, gravity "
                                      "extending the elbow; the support is removed and "
                                      "the flexors' stretch reflex catches "
                                      "the fall, beside a passive run. Writes angle, "
                                      "STIM and activation over time and the "
                                      "falls.");
  addModelAndOut(rcmd, *rf, "results/reflex");
  const auto& table = reflexTable();
  for (const auto& [option, field] : {std::pair{"--support-deg", "support_angle_deg"},
                                      {"--release", "release_s"},
                                      {"--end", "end_s"},
                                      {"--tau", "tau_s"},
                                      {"--thresholds", "thresholds"}}) {
    addFieldOption(rcmd, option, table, field, rf->reflex);
  }
  addFieldFlag(rcmd, "--hold-while-stretched", table, "hold_while_stretched", rf->reflex);
  rcmd->callback([rf] {
    const ArmModel model = readArmModel(rf->model);
    std::printf("%s", runReflexStudy(model, rf->reflex, rf->out).markdown.c_str());
  });
}

}  // namespace ehtm::cli
