// `ehtm optimise` and `ehtm transfer`: equilibrium points and their transfer.

#include <cstdio>
#include <memory>
#include <sstream>
#include <string>

#include "common/input_error.h"
#include "ehtm/commands.h"
#include "optimise/equilibrium_search.h"
#include "optimise/transfer.h"

namespace ehtm::cli {

namespace {

std::vector<double> parseAngles(const std::string& text) {
  std::vector<double> angles;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      angles.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError("--angles: '" + item +
                       "' is not a number (expected e.g. 45,95,145)");
    }
  }
  if (angles.empty()) throw InputError("--angles: no angle given");
  return angles;
}

struct OptimiseOptions {
  std::string model, out, angles{"45,95,145"}, criterion{"stiffness"},
      disturbance{"torque"};
  double t1{1.0}, disturbance_size{1.0}, disturbance_duration{0.5};
  unsigned seed{1};
  int starts{6}, threads{2};
  bool quiet{false}, gravity{false};
};

void printEquilibria(const EpsFile& eps) {
  for (const EquilibriumPoint& p : eps.equilibria) {
    std::printf(
        "  %6.1f deg: achieved %.3f deg, %.3f deg/s; stiffness %.2f N m/rad; disturbance "
        "displacement %.3f deg; groups",
        p.target_deg, p.achieved_angle_deg, p.achieved_speed_deg_s,
        p.static_stiffness_N_m_per_rad, p.disturbance_displacement_deg);
    for (const auto& [g, u] : p.group_stimulation) std::printf(" %s %.4f", g.c_str(), u);
    std::printf("\n");
  }
}

void runOptimise(const OptimiseOptions& o) {
  const ArmModel model = readArmModel(o.model);
  SearchOptions s;
  s.criterion = criterionFromName(o.criterion, "--criterion");
  s.t1_s = o.t1;
  s.seed = o.seed;
  s.starts = o.starts;
  s.threads = o.threads;
  s.quiet = o.quiet;
  s.gravity = o.gravity;
  s.disturbance_duration_s = o.disturbance_duration;
  if (o.disturbance == "torque") {
    s.disturbance.kind = ExternalLoad::Kind::kElbowTorque;
  } else if (o.disturbance == "hand-force") {
    // At the hand (forearm frame: 0.33 m distal along -y), pushing it into flexion.
    s.disturbance.kind = ExternalLoad::Kind::kForearmForce;
    s.disturbance.point_m = {0.0, -0.33, 0.0};
    s.disturbance.direction = {1.0, 0.0, 0.0};
  } else {
    throw InputError("--disturbance: \"" + o.disturbance +
                     "\" is not one of torque, hand-force");
  }
  s.disturbance.schedule = PiecewiseLinear::constant(o.disturbance_size);
  std::fprintf(
      stderr,
      "ehtm optimise: %s, criterion %s, seed %u, %d starts per angle, %d threads\n",
      model.name.c_str(), o.criterion.c_str(), s.seed, s.starts + 1, s.threads);
  const SearchReport r = findEquilibria(model, parseAngles(o.angles), s);
  writeEpsFile(r.eps, o.out);
  std::printf(
      "%s: %zu equilibria in %.2f s wall, %ld static evaluations (%ld failed), %ld "
      "simulations; wrote %s\n",
      model.name.c_str(), r.eps.equilibria.size(), r.wall_time_s, r.evaluations,
      r.failures, r.simulations, o.out.c_str());
  printEquilibria(r.eps);
  if (!r.all_verified) {
    throw SimulationFailed(
        "an equilibrium did not hold in simulation (Eqs. 10, 11); see " + o.out);
  }
}

struct TransferOptions {
  std::string from_model, to_model, eps, out;
  int iterations{3};
};

void runTransfer(const TransferOptions& o) {
  const ArmModel from = readArmModel(o.from_model);
  const ArmModel to = readArmModel(o.to_model);
  const EpsFile eps = readEpsFile(o.eps, from);
  TransferSettings settings;
  settings.iterations = o.iterations;
  const TransferResult r = transferEquilibria(from, eps, to, settings);
  writeEpsFile(r.eps, o.out);
  std::printf("%s -> %s: angle error per iteration (deg)\n", from.name.c_str(),
              to.name.c_str());
  for (std::size_t k = 0; k < r.angle_error_deg.size(); ++k) {
    std::printf("  iteration %zu:", k + 1);
    for (double e : r.angle_error_deg[k]) std::printf(" %8.3f", e);
    std::printf("\n");
  }
  std::printf("wrote %s\n", o.out.c_str());
}

}  // namespace

void addOptimiseCommands(CLI::App& app) {
  auto opt = std::make_shared<OptimiseOptions>();
  CLI::App* cmd = app.add_subcommand("optimise",
                                     "Equilibrium points: for each target elbow angle, "
                                     "the six group stimulations in [0, 1] "
                                     "that hold it (static torque balance by NLopt "
                                     "COBYLA from seeded multi-starts, verified by "
                                     "simulation: |phi(t1) - target| < 0.5 deg, "
                                     "|dphi/dt(t1)| < 1 deg/s), minimising effort "
                                     "(sum of stimulations) or maximising stiffness (the "
                                     "least displacement under a constant "
                                     "disturbance after t1); writes them with the lambda "
                                     "targets (equilibrium fibre lengths).");
  cmd->add_option("--model", opt->model, "arm model file (JSON)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--angles", opt->angles, "target elbow angles [deg], comma separated")
      ->capture_default_str();
  cmd->add_option("--criterion", opt->criterion, "stiffness or effort")
      ->capture_default_str();
  cmd->add_option("--out", opt->out, "equilibrium file (JSON)")->required();
  cmd->add_option("--t1", opt->t1, "time at which the posture is checked [s]")
      ->capture_default_str();
  cmd->add_option(
         "--disturbance", opt->disturbance,
         "torque (about the elbow, + flexion) or hand-force (at the hand, anterior)")
      ->capture_default_str();
  cmd->add_option("--disturbance-size", opt->disturbance_size, "[N m] or [N]")
      ->capture_default_str();
  cmd->add_option("--disturbance-duration", opt->disturbance_duration,
                  "held after t1 [s]")
      ->capture_default_str();
  cmd->add_option("--seed", opt->seed, "seed of the random starting points")
      ->capture_default_str();
  cmd->add_option("--starts", opt->starts,
                  "random starting points per angle (besides a fixed one)")
      ->capture_default_str();
  cmd->add_option("--threads", opt->threads, "angles optimised in parallel")
      ->capture_default_str();
  cmd->add_flag("--gravity", opt->gravity,
                "with gravity (default: horizontal plane, none)");
  cmd->add_flag("--quiet", opt->quiet, "no progress display");
  cmd->callback([opt]() { runOptimise(*opt); });

  auto tr = std::make_shared<TransferOptions>();
  CLI::App* tcmd = app.add_subcommand(
      "transfer",
      "Transfer equilibrium points to another arm (paper section 4.4): each lambda "
      "target scaled "
      "by the ratio of the muscle's l_CEopt + l_SEE0 in the two models, then the hybrid "
      "(Kistemaker) controller run on the target arm, each muscle's final total "
      "stimulation "
      "becoming the next iteration's open-loop stimulation; no optimiser on the target "
      "arm.");
  tcmd->add_option("--from-model", tr->from_model, "source arm model")
      ->required()
      ->check(CLI::ExistingFile);
  tcmd->add_option("--eps", tr->eps, "source equilibrium file")
      ->required()
      ->check(CLI::ExistingFile);
  tcmd->add_option("--to-model", tr->to_model, "target arm model")
      ->required()
      ->check(CLI::ExistingFile);
  tcmd->add_option("--iterations", tr->iterations, "hybrid iterations")
      ->capture_default_str();
  tcmd->add_option("--out", tr->out, "target equilibrium file")->required();
  tcmd->callback([tr]() { runTransfer(*tr); });
}

}  // namespace ehtm::cli
