// `ehtm transfer`: equilibrium points from one arm to another (optimise/transfer.h).

#include <cstdio>
#include <memory>
#include <string>

#include "common/output_file.h"
#include "ehtm/commands.h"
#include "ehtm/options.h"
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
  tr->add_option("--from-model", o->model, "source arm model")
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
    const ArmModel from = readArmModel(o->model);
    const ArmModel to = readArmModel(o->to_model);
    checkWritable(o->out);
    const TransferResult r =
        transferEquilibria(from, readEpsFile(o->eps, from), to, o->transfer);
    writeEpsFile(r.eps, o->out);
    std::printf("%s -> %s: angle error per iteration (deg)\n", from.name.c_str(),
                to.name.c_str());
    for (std::size_t k = 0; k < r.angle_error_deg.size(); ++k) {
      std::printf("  iteration %zu:", k + 1);
      for (double e : r.angle_error_deg[k]) std::printf(" %8.3f", e);
      std::printf("\n");
    }
    std::printf("wrote %s\n", o->out.c_str());
  });
}

}  // namespace ehtm::cli
