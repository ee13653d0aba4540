// `ehtm muscle`: one muscle-tendon unit at a prescribed length.

#include <cstdio>
#include <memory>
#include <string>

#include "common/input_error.h"
#include "ehtm/commands.h"
#include "ehtm/csv_writer.h"
#include "muscle/muscle_file.h"
#include "sim/single_muscle.h"

namespace ehtm::cli {

namespace {

struct MuscleOptions {
  std::string params;
  double lmtu{0.0};
  std::string lmtu_curve;
  double duration{1.0};
  std::string stim{"0:0"};
  std::string out;
  double dt_out{0.001};
  double accuracy{1e-5};
  std::string integrator{"rk_merson"};
};

void runMuscle(const MuscleOptions& o) {
  const MuscleParameters params = readMuscleFile(o.params);
  SingleMuscleProtocol protocol;
  if (!o.lmtu_curve.empty()) {
    protocol.l_MTU_m = PiecewiseLinear::parse(o.lmtu_curve, "--lmtu-curve");
  } else {
    if (!(o.lmtu > 0.0)) throw outOfRange("command line", "--lmtu", o.lmtu, "(0, inf) m");
    protocol.l_MTU_m = PiecewiseLinear::constant(o.lmtu);
  }
  protocol.stim = PiecewiseLinear::parse(o.stim, "--stim");
  protocol.duration_s = o.duration;
  protocol.dt_out_s = o.dt_out;
  protocol.integrator.kind = integratorFromName(o.integrator, "--integrator");
  protocol.integrator.accuracy = o.accuracy;

  CsvWriter csv(o.out, singleMuscleCsvHeader());
  const SimulationStats stats =
      runSingleMuscle(params, protocol, [&](const SingleMuscleRow& r) {
        csv.row({r.t, r.stim, r.q, r.l_CE, r.v_CE, r.l_MTU, r.v_MTU, r.F_MTU, r.F_CE,
                 r.F_PEE, r.F_SEE, r.F_SDE});
      });
  reportRun("ehtm muscle", stats, o.out);
}

}  // namespace

void addMuscleCommand(CLI::App& app) {
  auto opts = std::make_shared<MuscleOptions>();
  CLI::App* cmd = app.add_subcommand(
      "muscle",
      "One muscle-tendon unit (MTU) with a prescribed length, integrated in time with a "
      "Simbody integrator. Writes a CSV with the columns t [s], stim [-], q [-], l_CE "
      "[m], "
      "v_CE [m/s], l_MTU [m], v_MTU [m/s], F_MTU, F_CE, F_PEE, F_SEE, F_SDE [N]; row 0 "
      "is "
      "the initial force equilibrium at t = 0.");
  cmd->add_option("--params", opts->params, "muscle parameter file (JSON, SI units)")
      ->required()
      ->check(CLI::ExistingFile);
  auto* lmtu =
      cmd->add_option("--lmtu", opts->lmtu, "constant (isometric) MTU length [m]");
  auto* curve =
      cmd->add_option("--lmtu-curve", opts->lmtu_curve,
                      "piecewise-linear MTU length over time, \"t:L,...\" [s:m]; "
                      "two pairs at one time make a step");
  lmtu->excludes(curve);
  cmd->add_option("--duration", opts->duration, "simulated time [s]")
      ->capture_default_str();
  cmd->add_option(
         "--stim", opts->stim,
         "piecewise-linear stimulation in [0, 1], \"t:value,...\" [s:-]; two pairs "
         "at one time make a step, e.g. \"0:0,0.1:0,0.1:1,1.1:1,1.1:0\"")
      ->capture_default_str();
  cmd->add_option("--out", opts->out, "output CSV file")->required();
  cmd->add_option("--dt-out", opts->dt_out, "output interval [s]")->capture_default_str();
  cmd->add_option("--accuracy", opts->accuracy, "integrator accuracy (relative) [-]")
      ->capture_default_str();
  cmd->add_option("--integrator", opts->integrator,
                  "rk_merson, rk3, rk_feldberg, cpodes, semi_explicit_euler2")
      ->capture_default_str();
  cmd->callback([opts, lmtu, curve]() {
    if (lmtu->count() == 0 && curve->count() == 0) {
      throw InputError("command line: one of --lmtu or --lmtu-curve is required");
    }
    runMuscle(*opts);
  });
}

}  // namespace ehtm::cli
