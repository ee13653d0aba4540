#include "experiment/reflex_study.h"

#include <cmath>

#include <cstdio>
#include <string>
#include "arm/arm_system.h"
#include "common/output_file.h"
#include "common/simulation_error.h"
#include "common/time_series.h"
#include "common/units.h"

namespace ehtm {

ReflexRun runReflex(const ArmModel& model, double omega, const ReflexSettings& st) {
  ArmSetup setup;
  for (const ArmMuscle& m : model.muscles) {
    ControllerParameters c;  // alpha, STIM 0: passive
    if (omega >= 0 && m.function == MuscleFunction::kFlexor) {
      c.type = ControllerType::kReflex;
      c.omega = omega;
      c.t_contr_s = st.release_s;
      c.tau_s = st.tau_s;
      c.reflex_hold_while_stretched = st.hold_while_stretched;
    }
    setup.controllers.push_back(c);
  }
  setup.support.enabled = true;
  setup.support.angle_rad = st.support_angle_deg * kRadPerDeg;
  setup.support.release_s = st.release_s;
  const ArmSystem arm(model, setup);
  ReflexRun run;
  run.omega = omega;
  bool falling = false;
  run.stats = arm.run(arm.initialState(st.support_angle_deg * kRadPerDeg), st.integrator,
                      st.end_s, st.dt_out_s, [&](const SimTK::State& s) {
                        const double angle = arm.angle(s) * kDegPerRad;
                        run.angle_deg.t.push_back(s.getTime());
                        run.angle_deg.value.push_back(angle);
                        std::vector<double> stim, q;
                        for (int i = 0; i < arm.muscleCount(); ++i) {
                          const MuscleOutputs& o = arm.muscle(i).outputs(s);
                          stim.push_back(o.stim.total);
                          q.push_back(o.q);
                          if (o.stim.reflex > 0 && run.first_fire_s < 0)
                            run.first_fire_s = s.getTime();
                        }
                        run.stim.push_back(stim);
                        run.q.push_back(q);
                        if (s.getTime() >= st.release_s) {
                          const double drop = st.support_angle_deg - angle;
                          const double speed = arm.angularSpeed(s);
                          if (run.fall_time_s < 0 && falling && speed >= 0) {
                            run.fall_time_s = s.getTime();
                            run.fall_deg = drop;
                          }
                          falling = falling || speed < -1e-3;
                          if (drop > run.largest_drop_deg) {
                            run.largest_drop_deg = drop;
                            run.drop_time_s = s.getTime();
                          }
                        }
                      });
  return run;
}

}  // namespace ehtm

namespace ehtm {

const FieldTable<ReflexSettings>& reflexTable() {
  using S = ReflexSettings;
  static const FieldTable<S> table = [] {
    FieldTable<S> t("Reflex settings",
                    "The settings of `ehtm reflex` (paper Fig. 14); each is an option.");
    t.number("support_angle_deg", &S::support_angle_deg, "deg", Range::from(-180, 180),
             "the support's angle, inside the model's range")
        .number("release_s", &S::release_s, "s", Range::positive(),
                "the support is removed, before end_s")
        .number("end_s", &S::end_s, "s", Range::from(0, 100, true), "end of each run")
        .number("tau_s", &S::tau_s, "s", Range::nonNegative(),
                "reflex delay: 0 or at least 0.001")
        .numbers("thresholds", &S::thresholds, "-", Range::nonNegative(),
                 "reflex strain thresholds omega, one run each")
        .boolean("hold_while_stretched", &S::hold_while_stretched,
                 "umat41's latch: the reflex stays on while stretched")
        .number("dt_out_s", &S::dt_out_s, "s", Range::from(1e-5, 0.1), "output interval")
        .object("integrator", &S::integrator, integratorTable(), "the integrator");
    return t;
  }();
  return table;
}

void validate(const ReflexSettings& st, const std::string& context) {
  reflexTable().validate(st, context);
  validate(st.integrator, context + ": integrator");
  if (!(st.release_s < st.end_s)) {
    throw InputError(context + ": release_s = " + formatNumber(st.release_s) +
                     " must be below end_s = " + formatNumber(st.end_s));
  }
  checkDelay(context, "tau_s", st.tau_s);
}

std::string reflexRunName(double omega) {
  return omega < 0
             ? "passive"
             : "omega_" + std::to_string(static_cast<int>(std::lround(100 * omega))) +
                   "pct";
}

ReflexStudy runReflexStudy(const ArmModel& model, const ReflexSettings& st,
                           const std::string& out_dir) {
  validate(st, "reflex settings");
  const bool writing = !out_dir.empty();
  if (writing) makeOutputFolder(out_dir);
  ReflexStudy study;
  std::string csv =
      "run,omega,first_fire_s,fall_deg,fall_time_s,largest_drop_deg,largest_drop_time_"
      "s\n";
  std::string rows;
  std::vector<double> omegas{-1.0};
  omegas.insert(omegas.end(), st.thresholds.begin(), st.thresholds.end());
  for (double omega : omegas) {
    ReflexRun r = runReflex(model, omega, st);
    const std::string name = reflexRunName(omega);
    const std::string path = out_dir + "/reflex_" + name + ".csv";
    if (writing) {
      TimeSeries ts{{"t", "angle_deg"}, {}};
      for (const ArmMuscle& m : model.muscles) {
        ts.columns.push_back(m.id + "_stim");
        ts.columns.push_back(m.id + "_q");
      }
      for (std::size_t i = 0; i < r.angle_deg.t.size(); ++i) {
        std::vector<double> row{r.angle_deg.t[i], r.angle_deg.value[i]};
        for (std::size_t k = 0; k < model.muscles.size(); ++k)
          row.insert(row.end(), {r.stim[i][k], r.q[i][k]});
        ts.rows.push_back(std::move(row));
      }
      writeCsv(ts, path);
    }
    if (r.stats.failed) {
      throw SimulationError(name + ": " + r.stats.failure +
                                (writing ? " (rows up to then are in " + path + ")" : ""),
                            r.stats.simulated_time_s);
    }
    char line[256];
    std::snprintf(line, sizeof line, "%s,%g,%s,%.4f,%.4f,%.4f,%.4f\n", name.c_str(),
                  omega, r.first_fire_s < 0 ? "" : std::to_string(r.first_fire_s).c_str(),
                  r.fall_deg, r.fall_time_s, r.largest_drop_deg, r.drop_time_s);
    csv += line;
    std::snprintf(
        line, sizeof line, "| %s | %s | %.2f | %.3f | %.2f | %.3f |\n", name.c_str(),
        r.first_fire_s < 0 ? "never"
                           : std::to_string(r.first_fire_s).substr(0, 5).c_str(),
        r.fall_deg, r.fall_time_s, r.largest_drop_deg, r.drop_time_s);
    rows += line;
    study.runs.push_back(std::move(r));
  }
  study.markdown =
      "# Stretch reflex (paper Fig. 14, falling forearm), " + model.name +
      "\n\nForearm on a support at " + formatNumber(st.support_angle_deg) +
      " deg, gravity extending the elbow, support removed at " +
      formatNumber(st.release_s) +
      " s; flexors run the stretch reflex (reference at the release, delay " +
      formatNumber(st.tau_s) +
      " s). Fall: the drop where the forearm is first arrested; "
      "largest drop: over the whole run.\n\n"
      "| run | reflex first fires (s) | fall (deg) | fall at (s) | largest drop "
      "(deg) | at (s) |\n"
      "|---|---|---|---|---|---|\n" +
      rows;
  if (writing) {
    writeTextFile(out_dir + "/reflex.csv", csv);
    writeTextFile(out_dir + "/reflex.md", study.markdown);
  }
  return study;
}

}  // namespace ehtm
