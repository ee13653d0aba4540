#include "experiment/kistemaker_study.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "arm/arm_system.h"
#include "common/input_error.h"
#include "common/json_fields.h"
#include "muscle/activation_dynamics.h"
#include "muscle/muscle_file.h"

namespace ehtm {

namespace {
constexpr double kDeg = M_PI / 180.0;

std::vector<double> numberArray(const nlohmann::json& j, const char* key,
                                const std::string& ctx) {
  const nlohmann::json& a = requireField(j, key, ctx);
  if (!a.is_array() || a.empty())
    throw InputError(ctx + ": field '" + key + "' must be a non-empty array of numbers");
  std::vector<double> out;
  for (const auto& v : a) {
    if (!v.is_number())
      throw InputError(ctx + ": field '" + key + "' must hold numbers, got " + v.dump());
    out.push_back(v.get<double>());
  }
  return out;
}

const EquilibriumPoint& equilibriumAt(const EpsFile& eps, double angle_deg) {
  for (const EquilibriumPoint& p : eps.equilibria) {
    if (std::fabs(p.target_deg - angle_deg) < 1e-9) return p;
  }
  throw InputError("equilibrium file of " + eps.model + " has no equilibrium at " +
                   formatNumber(angle_deg) + " deg");
}

// Piecewise constant: value[0] before the first switch, value[k] from switch k-1.
PiecewiseLinear switching(const std::vector<double>& values,
                          const std::vector<double>& switches) {
  std::vector<PiecewiseLinear::Point> points{{switches.front(), values[0]}};
  for (std::size_t k = 0; k < switches.size(); ++k) {
    if (k > 0) points.push_back({switches[k], values[k]});
    points.push_back({switches[k], values[k + 1]});
  }
  return PiecewiseLinear(points, "equilibrium schedule");
}

// Linear shifts of `duration` from each switch (a switch when duration is 0).
PiecewiseLinear shifting(const std::vector<double>& values,
                         const std::vector<double>& switches, double duration) {
  if (duration <= 0) return switching(values, switches);
  std::vector<PiecewiseLinear::Point> points{{switches.front(), values[0]}};
  for (std::size_t k = 0; k < switches.size(); ++k) {
    if (k > 0) points.push_back({switches[k], values[k]});
    points.push_back({switches[k] + duration, values[k + 1]});
  }
  return PiecewiseLinear(points, "lambda shift schedule");
}

}  // namespace

std::vector<double> KistemakerProtocol::equilibriumAngles() const {
  std::vector<double> a{start_angle_deg};
  a.insert(a.end(), target_angles_deg.begin(), target_angles_deg.end());
  return a;
}

KistemakerProtocol readKistemakerProtocol(const std::string& path) {
  const nlohmann::json j = readJsonFile(path);
  checkFields(j,
              {"description", "start_angle_deg", "target_angles_deg", "switch_times_s",
               "end_time_s", "dt_out_s", "kp", "kd_s", "delay_s", "movement_duration_s",
               "lambda_shift_duration_s", "lambda_shift_source",
               "movement_duration_source", "settling_band_deg", "score_dt_s",
               "optimisation", "transfer_iterations", "integrator"},
              path);
  KistemakerProtocol p;
  p.start_angle_deg = numberField(j, "start_angle_deg", path);
  p.target_angles_deg = numberArray(j, "target_angles_deg", path);
  p.switch_times_s = numberArray(j, "switch_times_s", path);
  if (p.switch_times_s.size() != p.target_angles_deg.size()) {
    throw InputError(
        path +
        ": fields 'switch_times_s' and 'target_angles_deg' must have the same length");
  }
  p.end_time_s = numberField(j, "end_time_s", path);
  for (std::size_t k = 0; k < p.switch_times_s.size(); ++k) {
    const double lo = k == 0 ? 0.0 : p.switch_times_s[k - 1];
    if (!(p.switch_times_s[k] >= lo && p.switch_times_s[k] < p.end_time_s)) {
      throw outOfRange(path, "switch_times_s", p.switch_times_s[k],
                       "[previous switch, end_time_s) s, increasing from 0");
    }
  }
  p.dt_out_s = numberField(j, "dt_out_s", path, p.dt_out_s);
  p.kp = numberField(j, "kp", path, p.kp);
  p.kd_s = numberField(j, "kd_s", path, p.kd_s);
  p.delay_s = numberField(j, "delay_s", path, p.delay_s);
  if (!(p.delay_s >= 0)) throw outOfRange(path, "delay_s", p.delay_s, "[0, inf) s");
  p.movement_duration_s =
      numberField(j, "movement_duration_s", path, p.movement_duration_s);
  if (!(p.movement_duration_s > 0)) {
    throw outOfRange(path, "movement_duration_s", p.movement_duration_s, "(0, inf) s");
  }
  p.lambda_shift_duration_s =
      numberField(j, "lambda_shift_duration_s", path, p.lambda_shift_duration_s);
  for (std::size_t k = 0; k < p.switch_times_s.size(); ++k) {
    const double next =
        k + 1 < p.switch_times_s.size() ? p.switch_times_s[k + 1] : p.end_time_s;
    if (!(p.lambda_shift_duration_s >= 0 &&
          p.switch_times_s[k] + p.lambda_shift_duration_s <= next)) {
      throw outOfRange(path, "lambda_shift_duration_s", p.lambda_shift_duration_s,
                       "[0, time to the next switch or the end] s");
    }
  }
  p.settling_band_deg = numberField(j, "settling_band_deg", path, p.settling_band_deg);
  p.score_dt_s = numberField(j, "score_dt_s", path, p.score_dt_s);
  p.transfer_iterations =
      static_cast<int>(numberField(j, "transfer_iterations", path, 3));
  if (j.contains("optimisation")) {
    const std::string ctx = path + ": optimisation";
    const nlohmann::json& o = j["optimisation"];
    checkFields(o, {"criterion", "seed", "starts", "t1_s"}, ctx);
    if (o.contains("criterion"))
      p.criterion = criterionFromName(stringField(o, "criterion", ctx), ctx);
    p.seed = static_cast<unsigned>(numberField(o, "seed", ctx, p.seed));
    p.starts = static_cast<int>(numberField(o, "starts", ctx, p.starts));
    p.t1_s = numberField(o, "t1_s", ctx, p.t1_s);
  }
  if (j.contains("integrator")) {
    const nlohmann::json& in = j["integrator"];
    const std::string ctx = path + ": integrator";
    checkFields(in, {"name", "accuracy", "max_step_s"}, ctx);
    if (in.contains("name"))
      p.integrator.kind = integratorFromName(stringField(in, "name", ctx), ctx);
    p.integrator.accuracy = numberField(in, "accuracy", ctx, p.integrator.accuracy);
    p.integrator.max_step_s = numberField(in, "max_step_s", ctx, p.integrator.max_step_s);
    validate(p.integrator, ctx);
  }
  return p;
}

SearchOptions kistemakerSearchOptions(const KistemakerProtocol& p) {
  SearchOptions s;
  s.criterion = p.criterion;
  s.seed = p.seed;
  s.starts = p.starts;
  s.t1_s = p.t1_s;
  return s;
}

MinimumJerkTrajectory referenceTrajectory(const KistemakerProtocol& p) {
  std::vector<MinimumJerkStep> steps;
  double from = p.start_angle_deg;
  for (std::size_t k = 0; k < p.target_angles_deg.size(); ++k) {
    steps.push_back(
        {p.switch_times_s[k], p.movement_duration_s, from, p.target_angles_deg[k]});
    from = p.target_angles_deg[k];
  }
  return MinimumJerkTrajectory(p.start_angle_deg, steps);
}

Signal referenceSignal(const KistemakerProtocol& p) {
  const MinimumJerkTrajectory ref = referenceTrajectory(p);
  Signal s;
  const long n = std::lround(p.end_time_s / p.dt_out_s);
  for (long k = 0; k <= n; ++k) {
    s.t.push_back(k * p.dt_out_s);
    s.value.push_back(ref.value(k * p.dt_out_s));
  }
  return s;
}

Signal readReferenceCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the reference file");
  std::string line;
  std::getline(in, line);
  Signal s;
  int row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::string a, b;
    std::getline(ss, a, ',');
    std::getline(ss, b, ',');
    try {
      s.t.push_back(std::stod(a));
      s.value.push_back(std::stod(b));
    } catch (const std::exception&) {
      throw InputError(path + ": row " + std::to_string(row) +
                       " is not 't,angle_deg' numbers: " + line);
    }
    if (s.t.size() > 1 && !(s.t.back() > s.t[s.t.size() - 2])) {
      throw InputError(path + ": row " + std::to_string(row) + ": times must increase");
    }
  }
  if (s.t.size() < 2) throw InputError(path + ": the reference needs at least two rows");
  return s;
}

void writeReferenceCsv(const Signal& reference, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot open the file for writing");
  out << "t,angle_deg\n";
  out.precision(10);
  for (std::size_t i = 0; i < reference.t.size(); ++i)
    out << reference.t[i] << "," << reference.value[i] << "\n";
}

ArmSetup kistemakerSetup(const ArmModel& model, const EpsFile& eps, ControllerType type,
                         const KistemakerProtocol& p) {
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
    c.type = type;
    c.stim_open = switching(stim, p.switch_times_s);
    c.lambda_m = shifting(lambda, p.switch_times_s, p.lambda_shift_duration_s);
    c.kp = p.kp;
    c.kd_s = p.kd_s;
    c.delay_s = p.delay_s;
    setup.controllers.push_back(c);
  }
  return setup;
}

KistemakerRun runKistemaker(
    const ArmModel& model, const EpsFile& eps, ControllerType type,
    const KistemakerProtocol& p,
    const std::function<void(const ArmSystem&, const SimTK::State&)>& row) {
  const ArmSystem arm(model, kistemakerSetup(model, eps, type, p));
  // At rest in the first equilibrium: its steady activations, fibres in equilibrium.
  const EquilibriumPoint& first = equilibriumAt(eps, p.start_angle_deg);
  std::vector<double> activation;
  for (const ArmMuscle& m : model.muscles) {
    activation.push_back(
        steadyActivationState(m.params.activation, first.stimulation.at(m.id)));
  }
  KistemakerRun run;
  run.stats = arm.run(
      arm.initialState(p.start_angle_deg * kDeg, activation), p.integrator, p.end_time_s,
      p.dt_out_s,
      [&](const SimTK::State& s) {
        run.angle_deg.t.push_back(s.getTime());
        run.angle_deg.value.push_back(arm.angle(s) / kDeg);
        run.omega_deg_s.t.push_back(s.getTime());
        run.omega_deg_s.value.push_back(arm.angularSpeed(s) / kDeg);
        if (row) row(arm, s);
      },
      // Without rows only q and u are read.
      row ? SimTK::Stage::Dynamics : SimTK::Stage::Velocity);
  return run;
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
