// `ehtm muscle`: one muscle-tendon unit at a prescribed length.

#include <memory>
#include <string>

#include "common/field_table.h"
#include "common/input_error.h"
#include "ehtm/commands.h"
#include "ehtm/options.h"
#include "muscle/muscle_file.h"
#include "sim/single_muscle.h"

namespace ehtm::cli {

namespace {
struct MuscleOptions {
  std::string params, out;
  SingleMuscleProtocol protocol;
};
}  // namespace

void addMuscleCommand(CLI::App& app) {
  auto o = std::make_shared<MuscleOptions>();
  CLI::App* cmd = app.add_subcommand(
      "muscle",
      "One muscle-tendon unit (MTU) with a prescribed length, integrated in time with a "
      "Simbody integrator. Writes a CSV with the columns t [s], stim [-], q [-], l_CE "
      "[m], "
      "v_CE [m/s], l_MTU [m], v_MTU [m/s], F_MTU, F_CE, F_PEE, F_SEE, F_SDE [N]; row 0 "
      "is "
      "the initial force equilibrium at t = 0.");
  cmd->add_option("--params", o->params, "muscle parameter file (JSON, SI units)")
      ->required()
      ->check(CLI::ExistingFile);
  const auto& table = singleMuscleTable();
  auto* lmtu = addFieldOption(cmd, "--lmtu", table, "l_MTU_m", o->protocol);
  auto* curve = addFieldOption(cmd, "--lmtu-curve", table, "l_MTU_m", o->protocol);
  lmtu->description("constant (isometric) MTU length [m]");
  curve->description(
      "piecewise-linear MTU length over time, \"t:L,...\" [s:m]; two pairs at one time "
      "make "
      "a step");
  lmtu->excludes(curve);
  addFieldOption(cmd, "--duration", table, "duration_s", o->protocol);
  addFieldOption(cmd, "--stim", table, "stim", o->protocol)
      ->description(
          "piecewise-linear stimulation in [0, 1], \"t:value,...\" [s:-]; two pairs at "
          "one "
          "time make a step, e.g. \"0:0,0.1:0,0.1:1,1.1:1,1.1:0\"; default 0");
  addFieldOption(cmd, "--dt-out", table, "dt_out_s", o->protocol);
  cmd->add_option_function<std::string>(
      "--controller",
      [o](const std::string& text) {  // read through the controller table, over --stim
        controllerTable().read(
            jsonFileOrInline(text, "--controller"), o->protocol.controller,
            !text.empty() && text.front() == '{' ? "--controller" : text);
      },
      "the muscle's controller: a JSON file or inline JSON with the fields of a "
      "protocol's controller (type, lambda_m, kp, kd_s, delay_s, ...); default alpha");
  addFieldOption(cmd, "--accuracy", integratorTable(), "accuracy",
                 o->protocol.integrator);
  addFieldOption(cmd, "--integrator", integratorTable(), "name", o->protocol.integrator);
  cmd->add_option("--out", o->out, "output CSV file")->required();
  cmd->callback([o, lmtu, curve] {
    if (lmtu->count() == 0 && curve->count() == 0)
      throw InputError("command line: one of --lmtu or --lmtu-curve is required");
    const MuscleParameters params = readMuscleFile(o->params);
    validate(o->protocol.integrator, "command line (--integrator, --accuracy)");
    reportRun("ehtm muscle", runSingleMuscleCsv(params, o->protocol, o->out), o->out);
  });
}

}  // namespace ehtm::cli
