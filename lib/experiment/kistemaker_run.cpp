#include "experiment/kistemaker_run.h"

#include "experiment/command_schedule.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

#include "common/field_table.h"
#include "common/format_cell.h"
#include "common/input_error.h"
#include "common/input_file.h"
#include "common/output_file.h"
#include "common/simulation_error.h"
#include "common/units.h"
#include "control/muscle_columns.h"
#include "muscle/activation_dynamics.h"

namespace ehtm {
namespace {

const EquilibriumPoint& equilibriumAt(const EquilibriumSet& eps, double angle_deg) {
  for (const EquilibriumPoint& p : eps.equilibria) {
    if (std::fabs(p.target_deg - angle_deg) < 1e-9) return p;
  }
  throw InputError("equilibrium file of " + eps.model + " has no equilibrium at " +
                   formatNumber(angle_deg) + " deg");
}

}  // namespace

ArmSetup kistemakerSetup(const ArmModel& model, const EquilibriumSet& eps,
                         const ControllerRow& row, const KistemakerProtocol& p) {
  validateRow(row, p, &model, "protocol");
  std::vector<const EquilibriumPoint*> eq;
  for (double a : p.equilibriumAngles()) eq.push_back(&equilibriumAt(eps, a));
  ArmSetup setup;
  setup.gravity = eps.gravity;
  for (const ArmMuscle& m : model.muscles) {
    std::vector<double> stim, lambda;
    for (const EquilibriumPoint* e : eq) {
      stim.push_back(e->stimulation.at(m.id));
      // The targets are the equilibrium fibre lengths (Eq. 14) for every
      // controller. (Lambda alone then gives no STIM at the equilibrium
      // itself and settles where its feedback balances the joint; shifting
      // its targets by STIM l_CEopt / kp would make it identical to
      // Kistemaker's hybrid.)
      lambda.push_back(e->lambda_m.at(m.id));
    }
    ControllerParameters c;
    c.type = row.type;
    if (row.command == CommandForm::kShift) {
      c.stim_open = switching(stim, p.switch_times_s);
      c.lambda_m = shifting(lambda, p.switch_times_s, rowShift(row, p));
    } else {
      c.stim_open = intermittentPieces(stim, p.switch_times_s, row.intermittent, true);
      c.lambda_m = intermittentPieces(lambda, p.switch_times_s, row.intermittent, false);
      if (row.type != ControllerType::kAlpha && !(c.lambda_m.minValue() > 0)) {
        throw outOfRange("protocol: controller row '" + row.label() + "' (muscle " +
                             m.id + " of " + model.name + ")",
                         "intermittent.levels", c.lambda_m.minValue(),
                         "levels whose lambda pieces stay > 0 m");
      }
    }
    c.kp = rowKp(row, p, m.group);
    c.kd_s = rowKd(row, p, m.group);
    c.delay_s = p.delay_s;
    setup.controllers.push_back(c);
  }
  return setup;
}

namespace {

// The row's setup with the variation applied (InputError if it is out of range).
ArmSetup variedSetup(const ArmModel& model, const EquilibriumSet& eps,
                     const ControllerRow& controller, const KistemakerProtocol& p,
                     const KistemakerVariation& variation) {
  const double scale = variation.stimulation_scale;
  if (!(scale >= 0 && std::isfinite(scale)))
    throw outOfRange("variation", "stimulation_scale", scale, "[0, inf)");
  if (!std::isfinite(variation.elbow_load_N_m))
    throw outOfRange("variation", "elbow_load_N_m", variation.elbow_load_N_m,
                     "finite numbers");
  ArmSetup setup = kistemakerSetup(model, eps, controller, p);
  if (scale != 1.0) {
    for (ControllerParameters& c : setup.controllers) {
      std::vector<PiecewiseLinear::Point> points = c.stim_open.points();
      for (PiecewiseLinear::Point& q : points) q.value = clamp01(scale * q.value);
      c.stim_open = PiecewiseLinear(points, "scaled stimulation");
    }
  }
  if (variation.elbow_load_N_m != 0.0) {
    ExternalLoad load;
    load.kind = ExternalLoad::Kind::kElbowTorque;
    load.schedule = PiecewiseLinear::constant(variation.elbow_load_N_m);
    setup.loads.push_back(load);
  }
  return setup;
}

// At rest in the first equilibrium: its steady activations (of the scaled
// stimulation), fibres in equilibrium.
SimTK::State startState(const ArmSystem& arm, const ArmModel& model,
                        const EquilibriumSet& eps, const KistemakerProtocol& p,
                        double stimulation_scale) {
  const EquilibriumPoint& first = equilibriumAt(eps, p.start_angle_deg);
  std::vector<double> activation;
  for (const ArmMuscle& m : model.muscles) {
    activation.push_back(steadyActivationState(
        m.params.activation, clamp01(stimulation_scale * first.stimulation.at(m.id))));
  }
  return arm.initialState(p.start_angle_deg * kRadPerDeg, activation);
}

}  // namespace

void checkKistemaker(const ArmModel& model, const EquilibriumSet& eps,
                     const ControllerRow& controller, const KistemakerProtocol& p,
                     const KistemakerVariation& variation) {
  const ArmSystem arm(model, variedSetup(model, eps, controller, p, variation));
  startState(arm, model, eps, p, variation.stimulation_scale);
}

KistemakerRun runKistemaker(
    const ArmModel& model, const EquilibriumSet& eps, const ControllerRow& controller,
    const KistemakerProtocol& p,
    const std::function<void(const ArmSystem&, const SimTK::State&)>& row,
    const KistemakerVariation& variation) {
  const ArmSystem arm(model, variedSetup(model, eps, controller, p, variation));
  const SimTK::State initial =
      startState(arm, model, eps, p, variation.stimulation_scale);
  KistemakerRun run;
  if (!row) {  // angle and speed only: read from the states, nothing realized for them
    run.stats = arm.runAngles(initial, p.integrator, p.end_time_s, p.dt_out_s,
                              [&](double t, double angle_rad, double speed_rad_s) {
                                run.angle_deg.t.push_back(t);
                                run.angle_deg.value.push_back(angle_rad * kDegPerRad);
                                run.omega_deg_s.t.push_back(t);
                                run.omega_deg_s.value.push_back(speed_rad_s * kDegPerRad);
                              });
    return run;
  }
  run.stats = arm.run(initial, p.integrator, p.end_time_s, p.dt_out_s,
                      [&](const SimTK::State& s) {
                        run.angle_deg.t.push_back(s.getTime());
                        run.angle_deg.value.push_back(arm.angle(s) * kDegPerRad);
                        run.omega_deg_s.t.push_back(s.getTime());
                        run.omega_deg_s.value.push_back(arm.angularSpeed(s) * kDegPerRad);
                        row(arm, s);
                      });
  return run;
}

std::vector<double> referencePeakVelocities(const Signal& reference,
                                            const KistemakerProtocol& p) {
  Signal speed;
  for (std::size_t i = 0; i + 1 < reference.t.size(); ++i) {
    speed.t.push_back(0.5 * (reference.t[i] + reference.t[i + 1]));
    speed.value.push_back((reference.value[i + 1] - reference.value[i]) /
                          (reference.t[i + 1] - reference.t[i]));
  }
  std::vector<double> peaks;
  for (std::size_t k = 0; k < p.switch_times_s.size(); ++k) {
    peaks.push_back(
        peakAbs(speed, p.switch_times_s[k], p.switch_times_s[k] + stepDuration(p, k)));
  }
  return peaks;
}

std::vector<ScoreColumn> scoreColumns(const KistemakerScore& s, std::size_t steps) {
  using K = ScoreColumn::Kind;
  const auto at = [](const std::vector<double>& v, std::size_t k) {
    return k < v.size() ? v[k] : NAN;
  };
  std::vector<ScoreColumn> out{{K::kMse, "mse_deg2", "MSE (deg^2)", s.mse_deg2}};
  for (std::size_t k = 0; k < steps; ++k) {
    const std::string n = std::to_string(k + 1);
    out.push_back({K::kPeakVelocity, "peak_velocity_step" + n + "_deg_s",
                   "peak velocity step " + n + " (deg/s)", at(s.peak_velocity_deg_s, k)});
  }
  for (std::size_t k = 0; k < steps; ++k) {
    const std::string n = std::to_string(k + 1);
    const double t = at(s.settling_time_s, k);
    out.push_back({K::kSettlingTime, "settling_time_step" + n + "_s",
                   "settling step " + n + " (s)", t < 0 ? NAN : t});
  }
  return out;
}

std::vector<std::string> scoreColumnNames(std::size_t steps) {
  std::vector<std::string> names;
  for (const ScoreColumn& c : scoreColumns(KistemakerScore{}, steps))
    names.push_back(c.name);
  return names;
}

KistemakerScore scoreRun(const KistemakerRun& run, const Signal& reference,
                         const KistemakerProtocol& p) {
  KistemakerScore s;
  s.mse_deg2 =
      meanSquaredError(run.angle_deg, reference, 0.0, p.end_time_s, p.score_dt_s);
  for (std::size_t k = 0; k < p.switch_times_s.size(); ++k) {
    const double t0 = p.switch_times_s[k];
    const double t1 =
        k + 1 < p.switch_times_s.size() ? p.switch_times_s[k + 1] : p.end_time_s;
    s.peak_velocity_deg_s.push_back(peakAbs(run.omega_deg_s, t0, t1));
    s.settling_time_s.push_back(
        settlingTime(run.angle_deg, p.target_angles_deg[k], p.settling_band_deg, t0, t1));
  }
  return s;
}

}  // namespace ehtm
