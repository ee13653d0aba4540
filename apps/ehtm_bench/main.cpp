// ehtm_bench: speed figures of ehtm-arm, printed as a table. A program, not a
// test: it measures, it does not judge.
//
// Cases: one EHTM contraction-dynamics evaluation (ns), a single-muscle
// isometric contraction integrated in Simbody, and the nine-muscle arms under
// the example protocols (real-time factor). Run from the repository root.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "arm/arm_protocol.h"
#include "arm/arm_system.h"
#include "muscle/contraction_dynamics.h"
#include "muscle/initial_equilibrium.h"
#include "sim/single_muscle.h"

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void benchContractionDynamics() {
  const ehtm::MuscleModel m(ehtm::withTable1Defaults(283.0, 0.10918, 0.19362));
  std::vector<double> ns;
  double sink = 0.0;
  const int n = 2000000;
  for (int rep = 0; rep < 7; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) {
      // Spread over both branches: v_MTU from -0.5 to 0.5 m/s.
      const double v_MTU = -0.5 + (i % 1000) * 1e-3;
      sink += ehtm::contractionDynamics(m, {0.105, 0.305, v_MTU, 0.6}).v_CE;
    }
    const auto t1 = std::chrono::steady_clock::now();
    ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / n);
  }
  std::printf("| EHTM contraction dynamics, one evaluation | %.1f ns | | | |\n", median(ns));
  if (sink == 12345.678) std::printf("%g\n", sink);  // keep the loop
}

void benchSingleMuscle() {
  ehtm::MuscleParameters p = ehtm::withTable1Defaults(283.0, 0.10918, 0.19362);
  ehtm::SingleMuscleProtocol protocol;
  protocol.l_MTU_m = ehtm::PiecewiseLinear::constant(0.31);
  protocol.stim = ehtm::PiecewiseLinear::parse("0:0,0.1:0,0.1:1,1.1:1,1.1:0", "bench");
  protocol.duration_s = 1.5;
  protocol.dt_out_s = 0.01;
  std::vector<double> wall;
  ehtm::SimulationStats stats;
  for (int rep = 0; rep < 7; ++rep) {
    stats = ehtm::runSingleMuscle(p, protocol, [](const ehtm::SingleMuscleRow&) {});
    wall.push_back(stats.wall_time_s);
  }
  const double w = median(wall);
  std::printf("| single muscle, 1.5 s isometric, rk_merson 1e-5 | %.3f ms | %.0fx | %ld | %ld |\n",
              1e3 * w, protocol.duration_s / w, stats.steps, stats.realizations);
}

void benchArm(const char* model_file, const char* protocol_file, const char* label,
              double delay_s = -1.0) {
  const ehtm::ArmModel model = ehtm::readArmModel(model_file);
  ehtm::ArmProtocol protocol = ehtm::readArmProtocol(protocol_file, model);
  if (delay_s >= 0) {
    for (auto& c : protocol.setup.controllers) c.delay_s = delay_s;
  }
  std::vector<double> wall;
  ehtm::SimulationStats stats;
  for (int rep = 0; rep < 5; ++rep) {
    const ehtm::ArmSystem arm(model, protocol.setup);
    const SimTK::State s0 =
        arm.initialState(protocol.start_angle_rad, ehtm::initialActivationStates(model, protocol));
    stats = arm.run(s0, protocol.integrator, protocol.duration_s, protocol.dt_out_s,
                    [](const SimTK::State&) {});
    wall.push_back(stats.wall_time_s);
  }
  const double w = median(wall);
  std::printf("| %s | %.2f ms | %.0fx | %ld | %ld |\n", label, 1e3 * w, protocol.duration_s / w,
              stats.steps, stats.realizations);
}

}  // namespace

int main() {
  std::printf("| case | median wall time | real-time factor | steps | realizations |\n");
  std::printf("|---|---|---|---|---|\n");
  benchContractionDynamics();
  benchSingleMuscle();
  benchArm("models/viva_female_arm.json", "experiments/examples/relaxed_3s.json",
           "female arm, 9 muscles, relaxed_3s (3 s, gravity), rk_merson 1e-5");
  benchArm("models/viva_female_arm.json", "experiments/examples/flexion_step.json",
           "female arm, 9 muscles, flexion_step (2 s), rk_merson 1e-5");
  benchArm("models/thums_v3_male_arm.json", "experiments/examples/relaxed_3s.json",
           "male arm, 9 muscles, relaxed_3s (3 s, gravity), rk_merson 1e-5");
  // The cost of the delay line: the same closed-loop hold without and with it.
  benchArm("models/viva_female_arm.json", "experiments/examples/hybrid_standard_hold_90deg_viva.json",
           "female arm, standard hybrid hold (2 s), no delay", 0.0);
  benchArm("models/viva_female_arm.json", "experiments/examples/hybrid_standard_hold_90deg_viva.json",
           "female arm, standard hybrid hold (2 s), 25 ms delay", 0.025);
  return 0;
}
