// ehtm_bench: speed figures of ehtm-arm, printed as tables. A program, not a
// test: it measures, it does not judge. Run from the repository root
// (scripts/bench.sh builds it optimised and runs it).
//
// Cases: one EHTM contraction-dynamics evaluation; a single-muscle
// isometric contraction; one realization of the arm and one evaluation of
// its direct right-hand side; the 3 s Kistemaker protocol with the hybrid
// controller on the female arm (rk_merson and dormand_prince, without and
// with a 25 ms delay, 1 and 10 ms outputs); the same with 1, 9, 36 and 90
// muscles; each integrator (Simbody's, rosenbrock_w, dormand_prince) at a few
// accuracies with its largest angle error against a tight reference; what
// sets the default integrator's steps (stiffness.h); the optimisation of
// the three equilibria on 1 and 2 threads; read OpenSim models (Arm26, the
// leg) beside the elbow; Arm26 reaching under the hybrid. `--only SECTION...`
// runs some of them (muscle, kistemaker, count, integrators, optimise, lsdyna,
// accuracy, stiffness, models, reach); `--eps FILE` takes
// the female arm's equilibria from a file instead of optimising them.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "arm/arm_outputs.h"
#include "arm/arm_protocol.h"
#include "arm/arm_system.h"
#include "bench_support.h"
#include "common/field_table.h"
#include "common/input_error.h"
#include "common/units.h"
#include "experiment/kistemaker_study.h"
#include "experiment/reach_study.h"
#include "lsdyna/export_arm.h"
#include "lsdyna/import_deck.h"
#include "model/model_muscles.h"
#include "model/osim_reader.h"
#include "multibody/model_file.h"
#include "multibody/model_run.h"
#include "muscle/contraction_dynamics.h"
#include "optimise/equilibrium_search.h"
#include "optimise/model_equilibrium.h"
#include "sim/single_muscle.h"
#include "stiffness.h"

namespace {

using namespace ehtm;  // no Eigen in this file
using bench::median;

// The median over `reps` runs of the wall time per call of body(i),
// i = 0 .. n-1 [s].
template <class Body>
double medianTimePerCall(int n, int reps, Body body) {
  std::vector<double> per_call;
  for (int rep = 0; rep < reps; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) body(i);
    per_call.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / n);
  }
  return median(per_call);
}

void header(const std::string& title) {
  std::printf(
      "\n%s\n\n| case | median wall time | real-time factor | steps | realizations |\n"
      "|---|---|---|---|---|\n",
      title.c_str());
}

void row(const std::string& label, double wall_s, double simulated_s,
         const SimulationStats& s) {
  std::printf("| %s | %.2f ms | %.0fx | %ld | %ld |\n", label.c_str(), 1e3 * wall_s,
              simulated_s / wall_s, s.steps, s.realizations);
}

void benchContractionDynamics() {
  const MuscleModel m(withTable1Defaults(283.0, 0.10918, 0.19362));
  double sink = 0.0;
  const double per_call = medianTimePerCall(2000000, 7, [&](int i) {
    const double v_MTU = -0.5 + (i % 1000) * 1e-3;  // both branches
    sink += contractionDynamics(m, {0.105, 0.305, v_MTU, 0.6}).v_CE;
  });
  std::printf("| EHTM contraction dynamics, one evaluation | %.1f ns | | | |\n",
              1e9 * per_call);
  if (sink == 12345.678) std::printf("%g\n", sink);
}

void benchSingleMuscle() {
  SingleMuscleProtocol protocol;
  protocol.l_MTU_m = PiecewiseLinear::constant(0.31);
  protocol.controller.stim_open =
      PiecewiseLinear::parse("0:0,0.1:0,0.1:1,1.1:1,1.1:0", "bench");
  protocol.duration_s = 1.5;
  protocol.dt_out_s = 0.01;
  std::vector<double> wall;
  SimulationStats stats;
  for (int rep = 0; rep < 7; ++rep) {
    stats = runSingleMuscle(withTable1Defaults(283.0, 0.10918, 0.19362), protocol,
                            [](const SingleMuscleRow&) {});
    wall.push_back(stats.wall_time_s);
  }
  row("single muscle, 1.5 s isometric, rk_merson 1e-5, 10 ms output", median(wall), 1.5,
      stats);
}

// The floor under every arm simulation: one realization to Acceleration of a
// bare Simbody pin joint with its joint-limit stop, after a change of q (no
// muscles, no integrator).
void benchBareRealization() {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  forces.setNumberOfThreads(1);
  const SimTK::Body::Rigid body(
      SimTK::MassProperties(1.2, SimTK::Vec3(0), SimTK::Inertia(0.04, 0.01, 0.04)));
  const SimTK::MobilizedBody::Pin forearm(matter.Ground(), SimTK::Transform(), body,
                                          SimTK::Transform());
  SimTK::Force::MobilityLinearStop(forces, forearm, SimTK::MobilizerQIndex(0), 200.0, 1.0,
                                   0.0, 2.6);
  system.realizeTopology();
  SimTK::State s = system.getDefaultState();
  const double per_call = medianTimePerCall(100000, 5, [&](int i) {
    s.updQ()[0] = 1.0 + 1e-9 * i;
    system.realize(s, SimTK::Stage::Acceleration);
  });
  std::printf(
      "| Simbody alone: one realization of a bare pin joint (no muscles) | %.2f us | | "
      "| |\n",
      1e6 * per_call);
}

// One realization to Acceleration of the female arm (nine muscles, hybrid
// controllers at the 95 deg equilibrium, no delay) after a change of q and u:
// what the integrator pays per right-hand side, without the integrator.
void benchArmRealization(const ArmModel& female, const EquilibriumSet& eps,
                         const KistemakerProtocol& p) {
  const ArmSystem arm(female,
                      kistemakerSetup(female, eps, ControllerType::kHybridKistemaker, p));
  SimTK::State s = arm.initialState(95 * kRadPerDeg);
  const double per_call = medianTimePerCall(20000, 5, [&](int i) {
    arm.forearm().setOneQ(s, 0, 95 * kRadPerDeg + 1e-9 * i);
    arm.forearm().setOneU(s, 0, 1e-9 * i);
    arm.system().realize(s, SimTK::Stage::Acceleration);
  });
  std::printf(
      "| female arm, nine muscles (hybrid): one realization, without the integrator | "
      "%.2f us | | | |\n",
      1e6 * per_call);
  // The same right-hand side evaluated directly (dormand_prince's), at the
  // same states.
  const ArmStepContext context = arm.stepContext(s);
  std::vector<double> y(s.getNY()), ydot(s.getNY());
  for (int i = 0; i < s.getNY(); ++i) y[i] = s.getY()[i];
  const int q = arm.dynamics().layout().q, u = arm.dynamics().layout().u;
  const double direct = medianTimePerCall(20000, 5, [&](int i) {
    y[q] = 95 * kRadPerDeg + 1e-9 * i;
    y[u] = 1e-9 * i;
    arm.dynamics().derivatives(context, 0.0, y.data(), ydot.data());
  });
  std::printf(
      "| female arm, nine muscles (hybrid): one evaluation of the direct right-hand "
      "side (arm/arm_dynamics.h) | %.2f us | | | |\n",
      1e6 * direct);
}

// The nine muscles replicated n/9 times, each copy with F_max / (n/9): the
// same dynamics, n muscles' cost.
ArmModel replicated(const ArmModel& model, int copies) {
  ArmModel m = model;
  m.muscles.clear();
  for (int c = 0; c < copies; ++c) {
    for (ArmMuscle mu : model.muscles) {
      mu.params.F_max /= copies;
      mu.params.dF_SEE0 /= copies;
      if (c > 0) mu.id += "_" + std::to_string(c);
      m.muscles.push_back(mu);
    }
  }
  return m;
}

EquilibriumSet replicatedEps(const EquilibriumSet& eps, const ArmModel& model,
                             int copies) {
  EquilibriumSet out = eps;
  for (EquilibriumPoint& p : out.equilibria) {
    for (int c = 1; c < copies; ++c) {
      for (const ArmMuscle& m : model.muscles) {
        p.stimulation[m.id + "_" + std::to_string(c)] = p.stimulation.at(m.id);
        p.lambda_m[m.id + "_" + std::to_string(c)] = p.lambda_m.at(m.id);
      }
    }
  }
  return out;
}

// The hybrid (Kistemaker) row, the case of every table below but the muscle's.
KistemakerRun timedHybrid(const ArmModel& model, const EquilibriumSet& eps,
                          const KistemakerProtocol& p, double* wall, int reps = 5) {
  return bench::timedKistemaker(model, eps, ControllerType::kHybridKistemaker, p, wall,
                                reps);
}

// Read models against the elbow: 3 s under a constant co-contraction from
// rest (experiments/arm26/cocontraction_hold.json; the leg from its default
// posture at STIM 0.1; the female elbow's co-contraction example stretched
// to 3 s), each the median of 5 runs without output files, rows every 1 ms
// (each row realizes its state: every muscle's path and columns) but for
// the one row that shows what the integration alone costs.
void benchModels() {
  header(
      "Read models (3 s, co-contraction, dormand_prince at the default accuracy), "
      "beside the elbow");
  const auto timed = [](const std::function<SimulationStats()>& run, double* wall) {
    std::vector<double> walls;
    SimulationStats stats;
    for (int rep = 0; rep < 5; ++rep) {
      const auto t0 = std::chrono::steady_clock::now();
      stats = run();
      walls.push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    *wall = median(walls);
    return stats;
  };
  const auto none = [](const std::vector<double>&) {};
  {
    const ArmModel female = readArmModel("models/viva_female_arm.json");
    ArmProtocol p = readArmProtocol(
        "experiments/examples/cocontraction_hold_90deg_viva.json", female);
    p.duration_s = 3.0;
    double wall = 0;
    const SimulationStats s = timed([&] { return simulateArm(female, p).stats; }, &wall);
    row("female elbow, 9 EHTMs (baseline: direct right-hand side)", wall, 3.0, s);
  }
  for (
      const auto& [label, file, protocol] :
      {std::tuple<const char*, const char*, const char*>{
           "Arm26, 6 EHTMs over wraps", "models/opensim/arm26.osim",
           R"({"start_posture_deg": {"r_shoulder_elev": 0, "r_elbow_flex": 90},
                "duration_s": 3, "initial_activation": "steady", "stimulation": {"all": 0.3}})"},
       {"Arm26, the same with one output row (the integration alone)",
        "models/opensim/arm26.osim",
        R"({"start_posture_deg": {"r_shoulder_elev": 0, "r_elbow_flex": 90}, "dt_out_s": 3,
             "duration_s": 3, "initial_activation": "steady", "stimulation": {"all": 0.3}})"},
       {"Leg6Dof9Musc, 9 EHTMs", "models/opensim/leg6dof9musc.osim",
        R"({"duration_s": 3, "initial_activation": "steady", "stimulation": {"all": 0.1}})"}}) {
    const OsimModel read = readOsim(file);
    const std::vector<MuscleParameters> muscles = ehtmMuscles(read.model, file);
    const ModelProtocol p =
        modelProtocolFromJson(nlohmann::json::parse(protocol), read.model, "bench");
    double wall = 0;
    const SimulationStats s =
        timed([&] { return runModel(read.model, muscles, p, none); }, &wall);
    row(std::string(label) + (s.failed ? " (failed: " + s.failure + ")" : ""), wall, 3.0,
        s);
  }
}

// Arm26 reaching under the Kistemaker hybrid: the bundled reach protocol's
// first two postures' steps cut to the Kistemaker timing (switches at 0 and
// 1.5 s, 3 s), the equilibria found once (timed on one thread), each run the
// median of 5 without output files; its largest angle error against the
// same run at accuracy 1e-9 beside each integrator's time.
void benchReach() {
  const ModelFile model = readModelFile("models/opensim/arm26.osim");
  nlohmann::json j = readJsonFile("experiments/arm26/reach.json");
  ReachProtocol p = reachProtocolFromJson(j, "experiments/arm26/reach.json");
  SearchOptions search = p.optimisation;
  search.quiet = true;
  search.threads = 1;
  const auto t0 = std::chrono::steady_clock::now();
  const SearchReport found =
      findModelEquilibria(model.model, model.muscles, p.postures, search);
  const double optimise_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  header(
      "Arm26 reaching (3 s, hybrid_kistemaker, shoulder 0 / elbow 30 -> 40 / 80 -> 10 / "
      "110 deg at 0 and 1.5 s), beside its equilibria");
  std::printf(
      "| the three postures' equilibria, 1 thread | %.0f ms | | %ld static evaluations | "
      "%ld simulations |\n",
      1e3 * optimise_s, found.evaluations, found.simulations);
  p.switch_times_s = {0.0, 1.5};
  p.end_time_s = 3.0;
  const ModelProtocol base = reachRunProtocol(
      model.model, found.eps, ControllerRow(ControllerType::kHybridKistemaker), p);
  const auto run = [&](const ModelProtocol& protocol,
                       std::vector<std::vector<double>>* rows) {
    return runModel(model.model, model.muscles, protocol,
                    [&](const std::vector<double>& r) {
                      if (rows) rows->push_back({r[0], r[1], r[3]});
                    });
  };
  ModelProtocol tight = base;
  tight.integrator.accuracy = 1e-9;
  tight.dt_out_s = 0.01;
  std::vector<std::vector<double>> reference;
  run(tight, &reference);
  for (const auto& [label, kind, accuracy, dt_out] :
       {std::tuple<const char*, IntegratorKind, double, double>{
            "dormand_prince, default accuracy, 1 ms rows", IntegratorKind::kDormandPrince,
            base.integrator.accuracy, 0.001},
        {"dormand_prince, default accuracy, 10 ms rows", IntegratorKind::kDormandPrince,
         base.integrator.accuracy, 0.01},
        {"rosenbrock_w 1e-4, 10 ms rows", IntegratorKind::kRosenbrockW, 1e-4, 0.01},
        {"rosenbrock_w 1e-3, 10 ms rows", IntegratorKind::kRosenbrockW, 1e-3, 0.01}}) {
    ModelProtocol protocol = base;
    protocol.integrator.kind = kind;
    protocol.integrator.accuracy = accuracy;
    protocol.dt_out_s = dt_out;
    std::vector<double> walls;
    SimulationStats stats;
    std::vector<std::vector<double>> rows;
    for (int rep = 0; rep < 5; ++rep) {
      rows.clear();
      const auto start = std::chrono::steady_clock::now();
      stats = run(protocol, &rows);
      walls.push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
              .count());
    }
    double error = 0;  // on the 10 ms grid both share
    const std::size_t stride = static_cast<std::size_t>(std::lround(0.01 / dt_out));
    for (std::size_t k = 0; k < reference.size() && k * stride < rows.size(); ++k)
      for (int c : {1, 2})
        error = std::max(error, std::fabs(rows[k * stride][static_cast<std::size_t>(c)] -
                                          reference[k][static_cast<std::size_t>(c)]));
    char text[160];
    std::snprintf(text, sizeof text, "%s (largest angle error %.2g deg)", label, error);
    row(text, median(walls), 3.0, stats);
  }
}

bool wanted(const std::vector<std::string>& only, const char* section) {
  return only.empty() || std::find(only.begin(), only.end(), section) != only.end();
}

// Both arms' hybrid row out as umat41 cards (THUMS units) and read back.
void benchLsDyna(const ArmModel& female, const EquilibriumSet& eps,
                 const KistemakerProtocol& p) {
  const ArmModel male = readArmModel("models/thums_v3_male_arm.json");
  const EquilibriumSet male_eps =
      transferEquilibria(female, eps, male, kistemakerTransferSettings(p)).eps;
  const std::string dir =
      (std::filesystem::temp_directory_path() / "ehtm_bench_lsdyna").string();
  std::filesystem::create_directories(dir);
  std::printf(
      "\nLS-DYNA: the hybrid row as umat41 cards (mm-ms-kg-kN) and back, median of 21\n\n"
      "| arm | export (library) | import (library) | cards |\n|---|---|---|---|\n");
  const ControllerRow hybrid(ControllerType::kHybridKistemaker);
  lsdyna::LsDynaExportOptions o;
  o.units = lsdyna::UnitSystem::kMmMsKgKN;
  for (const auto& [model, e] : {std::pair{&female, &eps}, std::pair{&male, &male_eps}}) {
    std::vector<double> out_s, in_s;
    std::size_t cards = 0;
    for (int rep = 0; rep < 21; ++rep) {
      const auto t0 = std::chrono::steady_clock::now();
      lsdyna::exportArmDeck(*model, *e, hybrid, p, o, dir + "/deck");
      const auto t1 = std::chrono::steady_clock::now();
      cards = lsdyna::importUmat41Deck(dir + "/deck/ehtm_umat41.k", o.units,
                                       dir + "/imported")
                  .size();
      const auto t2 = std::chrono::steady_clock::now();
      out_s.push_back(std::chrono::duration<double>(t1 - t0).count());
      in_s.push_back(std::chrono::duration<double>(t2 - t1).count());
    }
    std::printf("| %s | %.2f ms | %.2f ms | %zu |\n", model->name.c_str(),
                1e3 * median(out_s), 1e3 * median(in_s), cards);
  }
  std::filesystem::remove_all(dir);
}

// Accuracy at the defaults over every row of both arms: the largest angle
// error on the output grid and the MSE's relative change, against rk_merson
// at 1e-9 on the same equilibria, without and with a 25 ms delay.
void benchAccuracy(const ArmModel& female, const EquilibriumSet& eps,
                   KistemakerProtocol p) {
  const ArmModel male = readArmModel("models/thums_v3_male_arm.json");
  const EquilibriumSet male_eps =
      transferEquilibria(female, eps, male, kistemakerTransferSettings(p)).eps;
  const Signal reference = referenceSignal(p);
  std::printf(
      "\nAccuracy, every row of both arms (reference: rk_merson 1e-9, the same "
      "equilibria)"
      "\n\n| delay | integrator | accuracy | largest angle error (deg) | where | worst "
      "relative MSE change | evaluations |\n|---|---|---|---|---|---|---|\n");
  struct Case {
    IntegratorKind kind;
    double accuracy;
  };
  for (double delay : {0.0, 0.025}) {
    p.delay_s = delay;
    std::vector<std::pair<KistemakerRun, double>> references;
    KistemakerProtocol tight = p;
    tight.integrator = {IntegratorKind::kRungeKuttaMerson, 1e-9};
    std::vector<std::string> names;
    for (const auto& [model, e] :
         {std::pair{&female, &eps}, std::pair{&male, &male_eps}}) {
      for (const ControllerRow& r : p.controllers) {
        const KistemakerRun ref = runKistemaker(*model, *e, r, tight, {});
        references.push_back({ref, scoreRun(ref, reference, tight).mse_deg2});
        names.push_back(model->name + " " + r.label());
      }
    }
    // rk_merson 1e-5 was the default before issue 25; the default is
    // IntegratorSettings{} (the row marked "default": each row's run at the
    // default for its system, the delayed one where its controller reads a
    // delayed signal; the row lists the accuracies its runs report).
    for (const Case& c : {Case{IntegratorKind::kRungeKuttaMerson, 1e-5},
                          Case{IntegratorKind::kDormandPrince, 1e-5},
                          Case{IntegratorKind::kDormandPrince, 5e-6},
                          Case{IntegratorKind::kDormandPrince, 2e-6},
                          Case{IntegratorKind::kDormandPrince, 1e-6},
                          Case{IntegratorKind::kDormandPrince, 5e-7},
                          Case{IntegratorSettings{}.kind, IntegratorSettings{}.accuracy},
                          Case{IntegratorKind::kDormandPrince, 1e-7}}) {
      KistemakerProtocol q = p;
      q.integrator.kind = c.kind;
      q.integrator.accuracy = c.accuracy;
      double worst = 0, worst_mse = 0;
      long evaluations = 0;
      std::string where;
      std::set<double, std::greater<>> used;  // the accuracies the runs report
      std::size_t k = 0;
      for (const auto& [model, e] :
           {std::pair{&female, &eps}, std::pair{&male, &male_eps}}) {
        for (const ControllerRow& r : p.controllers) {
          const KistemakerRun run = runKistemaker(*model, *e, r, q, {});
          const KistemakerRun& ref = references[k].first;
          evaluations += run.stats.realizations;
          used.insert(run.stats.accuracy);
          const bench::LargestDifference d =
              bench::largestDifference(run.angle_deg, ref.angle_deg);
          if (d.value > worst) {
            worst = d.value;
            where = names[k] + " at " + std::to_string(d.t_s).substr(0, 5) + " s";
          }
          const double mse = scoreRun(run, reference, q).mse_deg2;
          worst_mse = std::max(worst_mse, std::fabs(mse / references[k].second - 1));
          ++k;
        }
      }
      std::string accuracy;
      for (double a : used) accuracy += (accuracy.empty() ? "" : ", ") + formatNumber(a);
      if (c.accuracy == 0) accuracy = "default (" + accuracy + ")";
      std::printf("| %.0f ms | %s | %s | %.3g | %s | %.3g %% | %ld |\n", delay * 1e3,
                  integratorName(c.kind), accuracy.c_str(), worst, where.c_str(),
                  100 * worst_mse, evaluations);
    }
  }
}

int runBench(const std::vector<std::string>& only, const std::string& eps_path) {
  if (wanted(only, "models")) benchModels();
  if (wanted(only, "reach")) benchReach();
  if (wanted(only, "muscle")) {
    header("Muscle");
    benchContractionDynamics();
    benchBareRealization();
    benchSingleMuscle();
  }
  if (!wanted(only, "muscle") && !wanted(only, "kistemaker") && !wanted(only, "count") &&
      !wanted(only, "integrators") && !wanted(only, "optimise") &&
      !wanted(only, "lsdyna") && !wanted(only, "accuracy") &&
      !wanted(only, "stiffness")) {
    return 0;
  }

  const ArmModel female = readArmModel("models/viva_female_arm.json");
  KistemakerProtocol p =
      readKistemakerProtocol("experiments/kistemaker2006/protocol.json");
  // The study's own first stage (optimised and verified), or a given file.
  const EquilibriumSet eps = bench::benchEquilibria(p, female, eps_path);

  if (wanted(only, "muscle")) {
    header("Arm");
    benchArmRealization(female, eps, p);
  }

  if (wanted(only, "lsdyna")) benchLsDyna(female, eps, p);
  if (wanted(only, "accuracy")) benchAccuracy(female, eps, p);
  if (wanted(only, "stiffness")) bench::benchStiffness(female, eps, p);

  if (wanted(only, "kistemaker")) {
    header(
        "Kistemaker protocol (3 s), hybrid (Kistemaker) controller, female arm, "
        "accuracy " +
        (p.integrator.accuracy > 0 ? formatNumber(p.integrator.accuracy)
                                   : std::string("the default")));
    for (IntegratorKind kind :
         {IntegratorKind::kRungeKuttaMerson, IntegratorKind::kDormandPrince}) {
      for (double dt_out : {0.001, 0.01}) {
        for (double delay : {0.0, 0.025}) {
          KistemakerProtocol q = p;
          q.integrator.kind = kind;
          q.dt_out_s = dt_out;
          q.delay_s = delay;
          double wall = 0;
          const KistemakerRun run = timedHybrid(female, eps, q, &wall);
          row(std::string(integratorName(kind)) + ", delay " +
                  std::to_string(static_cast<int>(1000 * delay)) + " ms, output every " +
                  std::to_string(static_cast<int>(1000 * dt_out)) + " ms",
              wall, 3.0, run.stats);
        }
      }
    }
  }

  if (wanted(only, "count")) {
    header(
        "Cost against the muscle count (3 s hybrid, 25 ms delay, 10 ms output, accuracy "
        "1e-5)");
    p.dt_out_s = 0.01;
    p.delay_s = 0.025;
    for (IntegratorKind kind :
         {IntegratorKind::kRungeKuttaMerson, IntegratorKind::kDormandPrince}) {
      KistemakerProtocol q = p;
      q.integrator.kind = kind;
      const std::string by = std::string(", ") + integratorName(kind);
      ArmModel one = female;
      one.muscles = {female.muscles[female.muscleIndex("BRAC")]};
      EquilibriumSet e = eps;
      for (EquilibriumPoint& point : e.equilibria) {
        point.stimulation = {{"BRAC", point.stimulation.at("BRAC")}};
        point.lambda_m = {{"BRAC", point.lambda_m.at("BRAC")}};
      }
      double wall = 0;
      const KistemakerRun run = timedHybrid(one, e, q, &wall);
      row("1 muscle (brachialis alone)" + by, wall, 3.0, run.stats);
      for (int copies : {1, 4, 10}) {
        const KistemakerRun r = timedHybrid(
            replicated(female, copies), replicatedEps(eps, female, copies), q, &wall, 3);
        row(std::to_string(9 * copies) + " muscles" + by, wall, 3.0, r.stats);
      }
    }
    p.integrator.kind = IntegratorKind::kRungeKuttaMerson;
  }

  if (wanted(only, "integrators")) {
    std::printf(
        "\nIntegrators (3 s hybrid, no delay, female arm; error: largest |angle - "
        "reference| "
        "on the 1 ms grid, reference rk_merson 1e-9)\n\n"
        "| integrator | accuracy / step | median wall time | real-time factor | steps | "
        "realizations | max angle error (deg) |\n|---|---|---|---|---|---|---|\n");
    p.delay_s = 0.0;
    p.dt_out_s = 0.001;
    KistemakerProtocol tight = p;
    tight.integrator.accuracy = 1e-9;
    double wall = 0;
    const KistemakerRun reference = timedHybrid(female, eps, tight, &wall, 1);
    struct Case {
      IntegratorKind kind;
      double accuracy, fixed_step;
    };
    for (const Case& c : std::vector<Case>{{IntegratorKind::kRungeKuttaMerson, 1e-3, 0},
                                           {IntegratorKind::kRungeKuttaMerson, 1e-4, 0},
                                           {IntegratorKind::kRungeKuttaMerson, 1e-5, 0},
                                           {IntegratorKind::kRungeKuttaMerson, 1e-6, 0},
                                           {IntegratorKind::kRungeKutta3, 1e-4, 0},
                                           {IntegratorKind::kRungeKutta3, 1e-5, 0},
                                           {IntegratorKind::kRungeKuttaFeldberg, 1e-5, 0},
                                           {IntegratorKind::kCPodes, 1e-4, 0},
                                           {IntegratorKind::kCPodes, 1e-5, 0},
                                           {IntegratorKind::kSemiExplicitEuler2, 1e-4, 0},
                                           {IntegratorKind::kExplicitEuler, 1e-3, 1e-4},
                                           {IntegratorKind::kRosenbrockW, 1e-4, 0},
                                           {IntegratorKind::kRosenbrockW, 1e-5, 0},
                                           {IntegratorKind::kRosenbrockW, 1e-6, 0},
                                           {IntegratorKind::kDormandPrince, 1e-4, 0},
                                           {IntegratorKind::kDormandPrince, 1e-5, 0},
                                           {IntegratorKind::kDormandPrince, 1e-6, 0}}) {
      KistemakerProtocol q = p;
      q.integrator.kind = c.kind;
      q.integrator.accuracy = c.accuracy;
      q.integrator.fixed_step_s = c.fixed_step;
      double w = 0;
      KistemakerRun run;
      try {
        run = timedHybrid(female, eps, q, &w, 3);
      } catch (const std::exception& e) {
        std::printf("| %s | %g | failed: %s | | | | |\n", integratorName(c.kind),
                    c.accuracy, e.what());
        continue;
      }
      double err = 0;
      for (std::size_t i = 0;
           i < run.angle_deg.t.size() && i < reference.angle_deg.t.size(); ++i) {
        err = std::max(err,
                       std::fabs(run.angle_deg.value[i] - reference.angle_deg.value[i]));
      }
      if (run.stats.failed) err = NAN;
      char acc[32];
      if (c.fixed_step > 0) {
        std::snprintf(acc, sizeof acc, "fixed %g s", c.fixed_step);
      } else {
        std::snprintf(acc, sizeof acc, "%g", c.accuracy);
      }
      std::printf("| %s | %s | %.2f ms | %.0fx | %ld | %ld | %.2e |\n",
                  integratorName(c.kind), acc, 1e3 * w, 3.0 / w, run.stats.steps,
                  run.stats.realizations, err);
    }
  }

  if (wanted(only, "optimise")) {
    std::printf(
        "\nOptimising the three equilibria of the female arm (stiffness, %d starts per "
        "angle)\n\n| threads | wall time | static evaluations | evaluations per second | "
        "verification simulations |\n|---|---|---|---|---|\n",
        p.optimisation.starts + 1);
    SearchOptions search = p.optimisation;
    search.quiet = true;
    for (int threads : {1, 2}) {
      search.threads = threads;
      std::vector<double> w;
      SearchReport r;
      for (int rep = 0; rep < 3; ++rep) {
        r = findEquilibria(female, p.equilibriumAngles(), search);
        w.push_back(r.wall_time_s);
      }
      std::printf("| %d | %.2f s | %ld | %.0f | %ld |\n", threads, median(w),
                  r.evaluations, r.evaluations / median(w), r.simulations);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "ehtm_bench: speed figures of ehtm-arm as Markdown tables (median wall time, "
      "real-time factor, integrator steps, realizations). Run from the repository root."};
  std::vector<std::string> only;
  app.add_option("--only", only, "sections to run (default: all)")
      ->check(CLI::IsMember({"muscle", "kistemaker", "count", "integrators", "optimise",
                             "lsdyna", "accuracy", "stiffness", "models", "reach"}));
  std::string eps_path;
  app.add_option("--eps", eps_path,
                 "the female arm's equilibria (eps.json) for the simulation cases, "
                 "instead of optimising them first");
  CLI11_PARSE(app, argc, argv);
  try {
    return runBench(only, eps_path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ehtm_bench: %s\n", e.what());
    return 2;
  }
}
