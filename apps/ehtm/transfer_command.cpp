// `ehtm transfer`: equilibrium points from one arm to another (optimise/transfer.h).

#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "common/field_table.h"
#include "common/output_file.h"
#include "ehtm/commands.h"
#include "ehtm/options.h"
#include "multibody/model_file.h"
#include "optimise/transfer.h"

namespace ehtm::cli {

namespace {
struct TransferOptions {
  std::string model, to_model, eps, out;
  TransferSettings transfer;
};
}  // namespace

void addTransferCommand(CLI::App& app) {
  auto o = std::make_shared<TransferOptions>();
  CLI::App* tr = app.add_subcommand(
      "transfer",
      "Transfer equilibrium points to another arm (paper section 4.4, transfer.h): "
      "lambda "
      "targets scaled by each muscle's l_CEopt + l_SEE0 ratio, then the hybrid "
      "controller "
      "run on the target arm, its final stimulation the next iteration's; no optimiser.");
  tr->add_option(
        "--from-model", o->model,
        "source arm model (with an equilibrium file of postures: any model file)")
      ->required()
      ->check(CLI::ExistingFile);
  tr->add_option("--eps", o->eps, "source equilibrium file")
      ->required()
      ->check(CLI::ExistingFile);
  tr->add_option("--to-model", o->to_model, "target arm model")
      ->required()
      ->check(CLI::ExistingFile);
  addFieldOption(tr, "--iterations", transferTable(), "iterations", o->transfer);
  tr->add_option("--out", o->out, "target equilibrium file")->required();
  tr->callback([o] {
    // A file of postures is a read model's: both models read as such.
    const nlohmann::json j = readJsonFile(o->eps);
    const bool postures = j.contains("equilibria") && j["equilibria"].is_array() &&
                          !j["equilibria"].empty() && j["equilibria"][0].is_object() &&
                          j["equilibria"][0].contains("posture_deg");
    TransferResult r;
    std::string from_name, to_name;
    if (postures) {
      const ModelFile from = readModelFile(o->model), to = readModelFile(o->to_model);
      checkWritable(o->out);
      r = transferEquilibria(from.model, from.muscles, epsFromJson(j, from.model, o->eps),
                             to.model, to.muscles, o->transfer);
      from_name = from.model.name;
      to_name = to.model.name;
    } else {
      const ArmModel from = readArmModel(o->model);
      const ArmModel to = readArmModel(o->to_model);
      checkWritable(o->out);
      r = transferEquilibria(from, epsFromJson(j, from, o->eps), to, o->transfer);
      from_name = from.name;
      to_name = to.name;
    }
    writeEpsFile(r.eps, o->out);
    std::printf("%s -> %s: %s error per iteration (deg)\n", from_name.c_str(),
                to_name.c_str(), postures ? "largest posture" : "angle");
    for (std::size_t k = 0; k < r.angle_error_deg.size(); ++k) {
      std::printf("  iteration %zu:", k + 1);
      for (double e : r.angle_error_deg[k]) std::printf(" %8.3f", e);
      std::printf("\n");
    }
    std::printf("wrote %s\n", o->out.c_str());
  });
}

}  // namespace ehtm::cli
