// `ehtm simulate` and `ehtm torque-angle`: the nine-muscle arm.

#include <cstdio>
#include <memory>
#include <string>

#include "arm/arm_outputs.h"
#include "ehtm/commands.h"
#include "multibody/model_file.h"
#include "multibody/model_run.h"

namespace ehtm::cli {

namespace {

struct ArmOptions {
  std::string model, protocol, out;
};

CLI::App* withModel(CLI::App* cmd, ArmOptions& o) {
  cmd->add_option("--model", o.model,
                  "arm model file (JSON), e.g. models/viva_female_arm.json; for "
                  "simulate also an OpenSim model (.osim), e.g. "
                  "models/opensim/arm26.osim")
      ->required()
      ->check(CLI::ExistingFile);
  return cmd;
}
}  // namespace

void addArmCommands(CLI::App& app) {
  auto o = std::make_shared<ArmOptions>();
  CLI::App* sim = withModel(
      app.add_subcommand("simulate",
                         "Simulate the arm, or an OpenSim model, under a "
                         "protocol. Writes a CSV (columns: docs/formats.md, Arm "
                         "run columns; docs/opensim.md for a model) and a "
                         "summary line on stderr."),
      *o);
  sim->add_option("--protocol", o->protocol,
                  "protocol file (JSON), e.g. experiments/examples/")
      ->required()
      ->check(CLI::ExistingFile);
  sim->add_option("--out", o->out, "output CSV file")->required();
  sim->callback([o] {
    if (isOsimPath(o->model)) {
      const ModelFile read = readModelFile(o->model);
      const ModelProtocol protocol = readModelProtocol(o->protocol, read.model);
      reportRun("ehtm simulate",
                simulateModelCsv(read.model, read.muscles, protocol, o->out), o->out);
      return;
    }
    const ArmModel model = readArmModel(o->model);
    const ArmProtocol protocol = readArmProtocol(o->protocol, model);
    reportRun("ehtm simulate", simulateArmCsv(model, protocol, o->out), o->out);
  });

  CLI::App* ta = withModel(
      app.add_subcommand(
          "torque-angle",
          "Isometric elbow torque at full activation over the elbow's angles: "
          "per muscle the MTU force [N], moment arm [m] and torque [N m] with "
          "the fibre in equilibrium, and the summed flexor and extensor torques "
          "[N m]; prints the peaks' angles."),
      *o);
  ta->add_option("--out", o->out, "output CSV file")->required();
  ta->callback([o] {
    const ArmModel model = readArmModel(o->model);
    const auto rows = writeTorqueAngleCsv(model, TorqueAngleRange{}, o->out);
    const TorqueAngleRow *flex = &rows.front(), *ext = &rows.front();
    for (const TorqueAngleRow& r : rows) {
      if (r.flexor_torque_N_m > flex->flexor_torque_N_m) flex = &r;
      if (r.extensor_torque_N_m > ext->extensor_torque_N_m) ext = &r;
    }
    std::printf(
        "%s: peak flexor torque %.1f N m at %.0f deg, peak extensor torque %.1f N m at "
        "%.0f "
        "deg (%s)\n",
        model.name.c_str(), flex->flexor_torque_N_m, flex->angle_deg,
        ext->extensor_torque_N_m, ext->angle_deg, o->out.c_str());
  });
}

}  // namespace ehtm::cli
