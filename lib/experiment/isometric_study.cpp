#include "experiment/isometric_study.h"

#include <cmath>
#include <cstdio>

#include "arm/arm_system.h"
#include "common/output_file.h"
#include "common/simulation_error.h"
#include "common/time_series.h"
#include "common/units.h"

namespace ehtm {

namespace {
constexpr double kPlateauWindow_s =
    0.1;  // the plateau: the mean over the run's last 0.1 s
}

const FieldTable<IsometricSettings>& isometricTable() {
  using S = IsometricSettings;
  static const FieldTable<S> table = [] {
    FieldTable<S> t(
        "Isometric settings",
        "The settings of `ehtm isometric` (paper Fig. 15); each is an option.");
    t.number("angle_deg", &S::angle_deg, "deg", Range::from(-180, 180),
             "elbow angle held by the lock, inside the model's range")
        .number("ramp_start_s", &S::ramp_start_s, "s", Range::positive(),
                "the extensors' STIM starts rising from 0")
        .number("ramp_end_s", &S::ramp_end_s, "s", Range::positive(),
                "STIM reaches 1, after ramp_start_s")
        .number("end_s", &S::end_s, "s", Range::from(0, 100, true),
                "end of the run, at least 0.1 s after ramp_end_s")
        .number("dt_out_s", &S::dt_out_s, "s", Range::from(1e-5, 0.1), "output interval")
        .number(
            "lock_stiffness_N_m_per_rad",
            [](S& s) -> double& { return s.lock.stiffness_N_m_per_rad; }, "N m/rad",
            Range::positive(), "stiffness of the joint lock")
        .number(
            "lock_damping_N_m_s_per_rad",
            [](S& s) -> double& { return s.lock.damping_N_m_s_per_rad; }, "N m s/rad",
            Range::nonNegative(), "damping of the joint lock")
        .object("integrator", &S::integrator, integratorTable(), "the integrator");
    return t;
  }();
  return table;
}

void validate(const IsometricSettings& st, const std::string& context) {
  isometricTable().validate(st, context);
  validate(st.integrator, context + ": integrator");
  if (!(st.ramp_start_s < st.ramp_end_s &&
        st.ramp_end_s + kPlateauWindow_s <= st.end_s)) {
    throw InputError(context + ": ramp_start_s = " + formatNumber(st.ramp_start_s) +
                     ", ramp_end_s = " + formatNumber(st.ramp_end_s) +
                     ", end_s = " + formatNumber(st.end_s) +
                     " must satisfy ramp_start_s < ramp_end_s <= end_s - 0.1 s");
  }
}

double lockNaturalFrequencyHz(const ArmModel& model, const JointLock& lock) {
  const ForearmSegment& f = model.forearm;
  const Vec3d& n = model.elbow.axis;  // unit
  Vec3d r;                            // joint centre to centre of mass
  for (int i = 0; i < 3; ++i) r[i] = f.com_m[i] - model.elbow.location_m[i];
  // I = n . (I_com + m (|r|^2 1 - r r^T)) n (parallel axis theorem).
  double r2 = 0, rn = 0, nIn = 0;
  for (int i = 0; i < 3; ++i) {
    r2 += r[i] * r[i];
    rn += r[i] * n[i];
    for (int j = 0; j < 3; ++j) nIn += n[i] * f.inertia_about_com_kg_m2[i][j] * n[j];
  }
  const double I = nIn + f.mass_kg * (r2 - rn * rn);
  return std::sqrt(lock.stiffness_N_m_per_rad / I) / (2 * M_PI);
}

IsometricRun runIsometric(const ArmModel& model_in, MuscleType muscle_type,
                          const IsometricSettings& st) {
  ArmModel model = model_in;
  std::vector<PiecewiseLinear> stim;
  for (ArmMuscle& m : model.muscles) {
    m.type = muscle_type;
    stim.push_back(
        m.function == MuscleFunction::kExtensor
            ? PiecewiseLinear({{0, 0}, {st.ramp_start_s, 0}, {st.ramp_end_s, 1}}, "ramp")
            : PiecewiseLinear::constant(0.0));
  }
  ArmSetup setup = ArmSystem::openLoop(stim);
  setup.gravity = false;
  setup.joint_lock = st.lock;
  setup.joint_lock.enabled = true;
  setup.joint_lock.angle_rad = st.angle_deg * kRadPerDeg;
  const ArmSystem arm(model, setup);
  IsometricRun run;
  run.stats = arm.run(
      arm.initialState(st.angle_deg * kRadPerDeg), st.integrator, st.end_s, st.dt_out_s,
      [&](const SimTK::State& s) {
        run.reaction_torque_N_m.t.push_back(s.getTime());
        run.reaction_torque_N_m.value.push_back(arm.lockTorque(s));
      },
      SimTK::Stage::Velocity);  // the lock's torque reads q and u
  if (!run.stats.failed) {
    run.calm = calmMeasures(run.reaction_torque_N_m, st.ramp_start_s, st.ramp_end_s,
                            kPlateauWindow_s);
  }
  return run;
}

IsometricStudy runIsometricStudy(const ArmModel& model, const IsometricSettings& st,
                                 const std::string& out_dir) {
  validate(st, "isometric settings");
  const bool writing = !out_dir.empty();
  if (writing) makeOutputFolder(out_dir);
  IsometricStudy study;
  study.lock_frequency_Hz = lockNaturalFrequencyHz(model, st.lock);
  std::string rows;
  std::string csv =
      "muscle_model,plateau_N_m,overshoot_N_m,ripple_N_m,ringing_N_m,dominant_frequency_"
      "Hz\n";
  for (MuscleType type : {MuscleType::kEhtm, MuscleType::kHill3}) {
    const char* name = muscleTypeNames().name(type);
    IsometricRun r = runIsometric(model, type, st);
    if (writing) {
      TimeSeries ts{{"t", "reaction_torque_N_m"}, {}};
      for (std::size_t i = 0; i < r.reaction_torque_N_m.t.size(); ++i)
        ts.rows.push_back({r.reaction_torque_N_m.t[i], r.reaction_torque_N_m.value[i]});
      writeCsv(ts, out_dir + "/isometric_" + name + ".csv");
    }
    if (r.stats.failed) {
      throw SimulationError(std::string(name) + ": " + r.stats.failure +
                                (writing ? " (rows up to then are in " + out_dir +
                                               "/isometric_" + name + ".csv)"
                                         : ""),
                            r.stats.simulated_time_s);
    }
    const CalmMeasures& c = r.calm;
    char line[256];
    std::snprintf(line, sizeof line, "%s,%.6g,%.6g,%.6g,%.6g,%.0f\n", name, c.plateau,
                  c.overshoot, c.ripple_peak_to_peak, c.ringing_peak_to_peak,
                  c.dominant_frequency_Hz);
    csv += line;
    std::snprintf(line, sizeof line, "| %s | %.3f | %.4f | %.4f | %.2e | %.0f |\n", name,
                  c.plateau, c.overshoot, c.ripple_peak_to_peak, c.ringing_peak_to_peak,
                  c.dominant_frequency_Hz);
    rows += line;
    study.runs.emplace_back(type, std::move(r));
  }
  const double ringing[2] = {study.runs[0].second.calm.ringing_peak_to_peak,
                             study.runs[1].second.calm.ringing_peak_to_peak};
  study.markdown =
      "# Isometric stability (paper Fig. 15), " + model.name + "\n\nElbow held at " +
      formatNumber(st.angle_deg) + " deg by a stiff joint lock (" +
      formatNumber(st.lock.stiffness_N_m_per_rad) + " N m/rad, " +
      formatNumber(st.lock.damping_N_m_s_per_rad) +
      " N m s/rad); extensor STIM ramps 0 -> 1 over " + formatNumber(st.ramp_start_s) +
      "-" + formatNumber(st.ramp_end_s) + " s, held to " + formatNumber(st.end_s) +
      " s; gravity off. Joint reaction = the lock's torque. Plateau: mean over the last "
      "0.1 s; "
      "overshoot above it after the ramp's start; ripple: peak to peak after the ramp's "
      "end; "
      "ringing: peak to peak of the signal minus its 20 ms moving average there; "
      "frequency: "
      "the ringing's largest DFT amplitude.\n\n"
      "| muscle model | plateau (N m) | overshoot (N m) | ripple after the ramp (N m) | "
      "ringing (N m) | dominant frequency (Hz) |\n"
      "|---|---|---|---|---|---|\n" +
      rows + "\nThe " + (ringing[0] > ringing[1] ? "EHTM" : "three-element") +
      " run rings more (ringing " + formatNumber(std::max(ringing[0], ringing[1])) +
      " vs " + formatNumber(std::min(ringing[0], ringing[1])) +
      " N m). The forearm alone on the lock spring rings at " +
      formatNumber(std::round(10 * study.lock_frequency_Hz) / 10) +
      " Hz (sqrt(k / I) / 2 pi): a ringing there is mechanical.\n";
  if (writing) {
    writeTextFile(out_dir + "/isometric.csv", csv);
    writeTextFile(out_dir + "/isometric.md", study.markdown);
  }
  return study;
}

}  // namespace ehtm
