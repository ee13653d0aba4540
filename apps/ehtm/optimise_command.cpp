// `ehtm optimise`: equilibrium points (optimise/equilibrium_search.h).

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "common/output_file.h"
#include "ehtm/commands.h"
#include "ehtm/options.h"
#include "multibody/model_file.h"
#include "optimise/equilibrium_search.h"
#include "optimise/model_equilibrium.h"

namespace ehtm::cli {

namespace {
struct OptimiseOptions {
  std::string model, out, angles{"45,95,145"}, postures;
  SearchOptions search;
};

// --postures: a read model's postures (optimise/model_equilibrium.h).
void optimisePostures(const OptimiseOptions& o) {
  const ModelFile file = readModelFile(o.model);
  const std::vector<NamedPosture> postures = readPostureList(o.postures, file.model);
  checkWritable(o.out);
  std::fprintf(stderr,
               "ehtm optimise: %s, %zu postures, criterion %s, seed %u, %d starts each\n",
               file.model.name.c_str(), postures.size(),
               criterionName(o.search.criterion), o.search.seed, o.search.starts + 1);
  const SearchReport r =
      findModelEquilibria(file.model, file.muscles, postures, o.search, o.postures);
  writeEpsFile(r.eps, o.out);
  std::printf(
      "%s: %zu equilibria in %.2f s wall, %ld static evaluations (%ld failed), %ld "
      "simulations; wrote %s\n",
      file.model.name.c_str(), r.eps.equilibria.size(), r.wall_time_s, r.evaluations,
      r.failures, r.simulations, o.out.c_str());
  for (const EquilibriumPoint& p : r.eps.equilibria) {
    std::printf("  posture");
    for (const auto& [name, value] : p.posture_deg) {
      const auto a = p.achieved_posture_deg.find(name);
      std::printf(" %s %g (achieved %.3f)", name.c_str(), value,
                  a == p.achieved_posture_deg.end() ? NAN : a->second);
    }
    std::printf("; fastest %.3f deg/s; weakest stiffness %.2f N m/rad; STIM",
                p.achieved_speed_deg_s, p.static_stiffness_N_m_per_rad);
    for (const auto& [m, u] : p.stimulation) std::printf(" %s %.4f", m.c_str(), u);
    std::printf("\n");
  }
  if (!r.all_verified)
    throw SimulationError(
        "an equilibrium did not hold in simulation (Eqs. 10, 11); see " + o.out);
}
}  // namespace

void addOptimiseCommand(CLI::App& app) {
  auto o = std::make_shared<OptimiseOptions>();
  CLI::App* cmd = app.add_subcommand(
      "optimise",
      "Equilibrium points: for each target elbow angle, the group stimulations in [0, 1] "
      "that hold it (static torque balance by NLopt COBYLA from seeded multi-starts, "
      "verified by simulation, Eqs. 10, 11), minimising effort or maximising stiffness "
      "(Eqs. 12, 13); writes them with the lambda targets (equilibrium fibre lengths).");
  cmd->add_option("--model", o->model,
                  "arm model file (JSON), or with --postures any model file (.osim too)")
      ->required()
      ->check(CLI::ExistingFile);
  CLI::Option* angles =
      cmd->add_option("--angles", o->angles, "target elbow angles [deg], comma separated")
          ->capture_default_str();
  cmd->add_option("--postures", o->postures,
                  "postures of a model with several coordinates (JSON list of "
                  "{coordinate: deg or m}, every free coordinate named)")
      ->check(CLI::ExistingFile)
      ->excludes(angles);
  cmd->add_option("--out", o->out, "equilibrium file (JSON)")->required();
  const auto& table = searchTable();
  for (const auto& [option, field] :
       {std::pair{"--criterion", "criterion"},
        {"--t1", "t1_s"},
        {"--seed", "seed"},
        {"--starts", "starts"},
        {"--disturbance", "disturbance"},
        {"--disturbance-size", "disturbance_size"},
        {"--disturbance-duration", "disturbance_duration_s"}}) {
    addFieldOption(cmd, option, table, field, o->search);
  }
  addFieldFlag(cmd, "--gravity", table, "gravity", o->search);
  cmd->add_option("--threads", o->search.threads, "angles optimised in parallel")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_flag("--quiet", o->search.quiet, "no progress display");
  cmd->callback([o] {
    if (!o->postures.empty()) return optimisePostures(*o);
    const ArmModel model = readArmModel(o->model);
    checkWritable(o->out);
    std::fprintf(stderr,
                 "ehtm optimise: %s, criterion %s, seed %u, %d starts per angle\n",
                 model.name.c_str(), criterionName(o->search.criterion), o->search.seed,
                 o->search.starts + 1);
    const SearchReport r = findEquilibria(model, parseNumberList(o->angles, "--angles"),
                                          o->search, "--angles");
    writeEpsFile(r.eps, o->out);
    std::printf(
        "%s: %zu equilibria in %.2f s wall, %ld static evaluations (%ld failed), %ld "
        "simulations; wrote %s\n",
        model.name.c_str(), r.eps.equilibria.size(), r.wall_time_s, r.evaluations,
        r.failures, r.simulations, o->out.c_str());
    for (const EquilibriumPoint& p : r.eps.equilibria) {
      std::printf(
          "  %6.1f deg: achieved %.3f deg, %.3f deg/s; stiffness %.2f N m/rad; "
          "disturbance displacement %.3f deg; groups",
          p.target_deg, p.achieved_angle_deg, p.achieved_speed_deg_s,
          p.static_stiffness_N_m_per_rad, p.disturbance_displacement_deg);
      for (const auto& [g, u] : p.group_stimulation)
        std::printf(" %s %.4f", g.c_str(), u);
      std::printf("\n");
    }
    if (!r.all_verified)
      throw SimulationError(
          "an equilibrium did not hold in simulation (Eqs. 10, 11); see " + o->out);
  });
}

}  // namespace ehtm::cli
