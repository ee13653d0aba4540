// `ehtm isometric` and `ehtm reflex`: the paper's sections 3.3 and 4.2 on the arm.

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "common/input_error.h"
#include "ehtm/commands.h"
#include "experiment/isometric_study.h"
#include "experiment/reflex_study.h"

namespace ehtm::cli {

namespace {

struct IsometricOptions {
  std::string model, out{"results/isometric"};
  double lock_stiffness{2000.0}, lock_damping{0.5};
  std::string integrator{"rk_merson"};
  double accuracy{1e-5}, fixed_step{0.0};
};

void runIsometricCommand(const IsometricOptions& o) {
  const ArmModel model = readArmModel(o.model);
  makeFolder(o.out);
  IsometricSettings st;
  st.lock.stiffness_N_m_per_rad = o.lock_stiffness;
  st.lock.damping_N_m_s_per_rad = o.lock_damping;
  st.integrator.kind = integratorFromName(o.integrator, "--integrator");
  st.integrator.accuracy = o.accuracy;
  st.integrator.fixed_step_s = o.fixed_step;
  validate(st.integrator,
           "ehtm isometric (--accuracy sets accuracy, --fixed-step sets fixed_step_s)");
  std::string md =
      "# Isometric stability (paper Fig. 15), " + model.name +
      "\n\nElbow held at 90 deg by a stiff joint lock (" +
      formatNumber(o.lock_stiffness) + " N m/rad, " + formatNumber(o.lock_damping) +
      " N m s/rad); extensor STIM ramps 0 -> 1 over 0.3-0.7 s, held to 1 s; gravity off. "
      "Joint "
      "reaction = the lock's torque. Plateau: mean over 0.9-1 s; overshoot above it "
      "after 0.3 s; "
      "ripple: peak to peak over 0.7-1 s; ringing: peak to peak of the signal minus its "
      "20 ms "
      "moving average there; frequency: the ringing's largest DFT amplitude.\n\n"
      "| muscle model | plateau (N m) | overshoot (N m) | ripple after 0.7 s (N m) | "
      "ringing (N m) | "
      "dominant frequency (Hz) |\n"
      "|---|---|---|---|---|---|\n";
  std::FILE* csv = std::fopen((o.out + "/isometric.csv").c_str(), "w");
  if (csv == nullptr) throw InputError(o.out + "/isometric.csv: cannot open for writing");
  std::fprintf(csv,
               "muscle_model,plateau_N_m,overshoot_N_m,ripple_N_m,ringing_N_m,dominant_"
               "frequency_Hz\n");
  double ringing[2] = {0, 0};
  int k = 0;
  for (const char* type : {"ehtm", "hill3"}) {
    const IsometricRun r = runIsometric(model, type, st);
    if (r.stats.failed)
      throw SimulationFailed(std::string(type) + ": " + r.stats.failure);
    std::ofstream ts(o.out + "/isometric_" + type + ".csv");
    ts.precision(10);
    ts << "t,reaction_torque_N_m\n";
    for (std::size_t i = 0; i < r.reaction_torque_N_m.t.size(); ++i) {
      ts << r.reaction_torque_N_m.t[i] << "," << r.reaction_torque_N_m.value[i] << "\n";
    }
    const CalmMeasures& c = r.calm;
    std::fprintf(csv, "%s,%.6g,%.6g,%.6g,%.6g,%.0f\n", type, c.plateau, c.overshoot,
                 c.ripple_peak_to_peak, c.ringing_peak_to_peak, c.dominant_frequency_Hz);
    char row[256];
    std::snprintf(row, sizeof row, "| %s | %.3f | %.4f | %.4f | %.2e | %.0f |\n", type,
                  c.plateau, c.overshoot, c.ripple_peak_to_peak, c.ringing_peak_to_peak,
                  c.dominant_frequency_Hz);
    md += row;
    ringing[k++] = c.ringing_peak_to_peak;
  }
  md += std::string("\nThe ") + (ringing[0] > ringing[1] ? "EHTM" : "three-element") +
        " run rings more (ringing " + formatNumber(std::max(ringing[0], ringing[1])) +
        " vs " + formatNumber(std::min(ringing[0], ringing[1])) +
        " N m). The forearm alone on the lock spring rings at " +
        formatNumber(std::round(10 * lockNaturalFrequencyHz(model, st.lock)) / 10) +
        " Hz (sqrt(k / I) / 2 pi): a ringing there is mechanical.\n";
  std::fclose(csv);
  std::ofstream(o.out + "/isometric.md") << md;
  std::printf("%s", md.c_str());
}

struct ReflexOptions {
  std::string model, out{"results/reflex"};
  double support_deg{90}, release{0.3}, end{1.0}, tau{0.02};
  bool hold{false};
};

void runReflexCommand(const ReflexOptions& o) {
  const ArmModel model = readArmModel(o.model);
  makeFolder(o.out);
  ReflexSettings st;
  st.support_angle_deg = o.support_deg;
  st.release_s = o.release;
  st.end_s = o.end;
  st.tau_s = o.tau;
  st.hold_while_stretched = o.hold;
  if (!(o.release > 0 && o.release < o.end))
    throw outOfRange("--release", "release", o.release, "(0, end) s");
  std::string md =
      "# Stretch reflex (paper Fig. 14, falling forearm), " + model.name +
      "\n\nForearm on a support at " + formatNumber(o.support_deg) +
      " deg, gravity extending the elbow, support removed at " + formatNumber(o.release) +
      " s; flexors run the stretch reflex (reference at the release, delay " +
      formatNumber(o.tau) +
      " s). Fall: the drop where the forearm is first arrested; "
      "largest drop: over the whole run.\n\n"
      "| run | reflex first fires (s) | fall (deg) | fall at (s) | largest drop (deg) | "
      "at (s) |\n"
      "|---|---|---|---|---|---|\n";
  std::FILE* csv = std::fopen((o.out + "/reflex.csv").c_str(), "w");
  if (csv == nullptr) throw InputError(o.out + "/reflex.csv: cannot open for writing");
  std::fprintf(csv,
               "run,omega,first_fire_s,fall_deg,fall_time_s,largest_drop_deg,largest_"
               "drop_time_s\n");
  for (double omega : {-1.0, 0.05, 0.03, 0.02}) {
    const ReflexRun r = runReflex(model, omega, st);
    if (r.stats.failed) throw SimulationFailed(r.stats.failure);
    const std::string name =
        omega < 0
            ? "passive"
            : "omega_" + std::to_string(static_cast<int>(std::lround(100 * omega))) +
                  "pct";
    std::ofstream ts(o.out + "/reflex_" + name + ".csv");
    ts.precision(10);
    ts << "t,angle_deg";
    for (const ArmMuscle& m : model.muscles)
      ts << "," << m.id << "_stim," << m.id << "_q";
    ts << "\n";
    for (std::size_t i = 0; i < r.angle_deg.t.size(); ++i) {
      ts << r.angle_deg.t[i] << "," << r.angle_deg.value[i];
      for (std::size_t k = 0; k < model.muscles.size(); ++k)
        ts << "," << r.stim[i][k] << "," << r.q[i][k];
      ts << "\n";
    }
    std::fprintf(csv, "%s,%g,%s,%.4f,%.4f,%.4f,%.4f\n", name.c_str(), omega,
                 r.first_fire_s < 0 ? "" : std::to_string(r.first_fire_s).c_str(),
                 r.fall_deg, r.fall_time_s, r.largest_drop_deg, r.drop_time_s);
    char row[256];
    std::snprintf(
        row, sizeof row, "| %s | %s | %.2f | %.3f | %.2f | %.3f |\n", name.c_str(),
        r.first_fire_s < 0 ? "never"
                           : std::to_string(r.first_fire_s).substr(0, 5).c_str(),
        r.fall_deg, r.fall_time_s, r.largest_drop_deg, r.drop_time_s);
    md += row;
  }
  std::fclose(csv);
  std::ofstream(o.out + "/reflex.md") << md;
  std::printf("%s", md.c_str());
}

}  // namespace

void addStabilityCommands(CLI::App& app) {
  auto iso = std::make_shared<IsometricOptions>();
  CLI::App* cmd = app.add_subcommand(
      "isometric",
      "Isometric stability (paper Fig. 15): the elbow held at 90 deg by a stiff joint "
      "lock, the "
      "extensors' STIM ramped 0 -> 1 over 0.3-0.7 s; once with EHTM muscles, once with "
      "the "
      "three-element Hill baseline. Writes the joint reaction torque [N m] over time and "
      "the "
      "measures of calm (plateau, overshoot, ripple, dominant frequency).");
  cmd->add_option("--model", iso->model, "arm model file (JSON)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", iso->out, "output folder")->capture_default_str();
  cmd->add_option("--lock-stiffness", iso->lock_stiffness,
                  "joint lock stiffness [N m/rad]")
      ->capture_default_str();
  cmd->add_option("--lock-damping", iso->lock_damping, "joint lock damping [N m s/rad]")
      ->capture_default_str();
  cmd->add_option("--integrator", iso->integrator,
                  "rk_merson, rk3, rk_feldberg, cpodes, semi_explicit_euler2 or "
                  "explicit_euler (needs --fixed-step)")
      ->capture_default_str();
  cmd->add_option("--accuracy", iso->accuracy, "integrator accuracy [-]")
      ->capture_default_str();
  cmd->add_option("--fixed-step", iso->fixed_step,
                  "fixed step [s]; 0: error-controlled steps (LS-DYNA's explicit "
                  "solver on the paper's arm took 6.67e-5 s)")
      ->capture_default_str();
  cmd->callback([iso]() { runIsometricCommand(*iso); });

  auto rf = std::make_shared<ReflexOptions>();
  CLI::App* rcmd = app.add_subcommand("reflex",
                                      "Stretch reflex (paper Fig. 14) on the arm: the "
                                      "forearm rests on a support, gravity "
                                      "extending the elbow; the support is removed and "
                                      "the flexors' stretch reflex (omega 2, 3, "
                                      "5 %) catches the fall, beside a passive run. "
                                      "Writes angle, STIM and activation over time "
                                      "and the falls.");
  rcmd->add_option("--model", rf->model, "arm model file (JSON)")
      ->required()
      ->check(CLI::ExistingFile);
  rcmd->add_option("--out", rf->out, "output folder")->capture_default_str();
  rcmd->add_option("--support-deg", rf->support_deg, "support angle [deg]")
      ->capture_default_str();
  rcmd->add_option("--release", rf->release, "support removed at [s]")
      ->capture_default_str();
  rcmd->add_option("--end", rf->end, "end time [s]")->capture_default_str();
  rcmd->add_option("--tau", rf->tau, "reflex delay [s]")->capture_default_str();
  rcmd->add_flag("--hold-while-stretched", rf->hold,
                 "umat41's latch: the reflex stays on while stretched");
  rcmd->callback([rf]() { runReflexCommand(*rf); });
}

}  // namespace ehtm::cli
