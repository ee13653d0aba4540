#include "optimise/transfer.h"

#include <algorithm>
#include <cmath>

#include "arm/arm_system.h"
#include "common/input_error.h"
#include "common/simulation_error.h"
#include "common/units.h"
#include "multibody/model_run.h"
#include "muscle/activation_dynamics.h"
#include "optimise/model_equilibrium.h"

namespace ehtm {

const FieldTable<TransferSettings>& transferTable() {
  using T = TransferSettings;
  static const FieldTable<T> table = [] {
    FieldTable<T> t("Transfer settings",
                    "The settings of `ehtm transfer` (paper section 4.4).");
    t.integer("iterations", &T::iterations, Range::from(1, 100),
              "hybrid iterations on the target arm")
        .number("kp", &T::kp, "-", Range::any(), "position gain of Eq. 4")
        .number("kd_s", &T::kd_s, "s", Range::any(), "speed gain of Eq. 4")
        .number("delay_s", &T::delay_s, "s", Range::nonNegative(),
                "neural delay of the length feedback: 0 or at least 0.001")
        .object("integrator", &T::integrator, integratorTable(), "the integrator");
    return t;
  }();
  return table;
}

double lambdaScale(const ArmMuscle& from, const ArmMuscle& to) {
  return (to.params.l_CEopt + to.params.l_SEE0) /
         (from.params.l_CEopt + from.params.l_SEE0);
}

namespace {

void checkSettings(const TransferSettings& settings, const EquilibriumSet& eps) {
  transferTable().validate(settings, "transfer");
  checkDelay("transfer", "delay_s", settings.delay_s);
  validate(settings.integrator, "transfer: integrator");
  if (!(eps.t1_s > 0))
    throw outOfRange("transfer: " + eps.model, "t1_s", eps.t1_s, "(0, inf) s");
}

ControllerParameters hybrid(double stim, double lambda,
                            const TransferSettings& settings) {
  ControllerParameters c;
  c.type = ControllerType::kHybridKistemaker;
  c.stim_open = PiecewiseLinear::constant(stim);
  c.lambda_m = PiecewiseLinear::constant(lambda);
  c.kp = settings.kp;
  c.kd_s = settings.kd_s;
  c.delay_s = settings.delay_s;
  return c;
}

// A transferred point: the target's final stimulations and scaled targets;
// what only the optimiser measures (groups, disturbance, stiffness) is gone.
void storeTransferred(const std::vector<std::string>& muscles,
                      const std::vector<double>& stim, const std::vector<double>& lambda,
                      EquilibriumPoint* p) {
  for (std::size_t i = 0; i < muscles.size(); ++i) {
    p->stimulation[muscles[i]] = stim[i];
    p->lambda_m[muscles[i]] = lambda[i];
  }
  p->group_stimulation.clear();
  p->disturbance_displacement_deg = 0;
  p->static_stiffness_N_m_per_rad = 0;
}

}  // namespace

TransferResult transferEquilibria(const MultibodyModel& from,
                                  const std::vector<MuscleParameters>& from_muscles,
                                  const EquilibriumSet& eps, const MultibodyModel& to,
                                  const std::vector<MuscleParameters>& to_muscles,
                                  const TransferSettings& settings) {
  checkSettings(settings, eps);
  std::vector<std::size_t> source;  // per target muscle: its source muscle
  for (const ModelMuscle& m : to.muscles) {
    const int i = from.muscleIndex(m.name);
    if (i < 0)
      throw InputError(to.source + ": muscle " + m.name + " has no counterpart in " +
                       from.source);
    source.push_back(static_cast<std::size_t>(i));
  }
  const std::vector<std::string> columns = modelRunColumns(to);
  std::vector<std::size_t> stim_column;
  for (const ModelMuscle& m : to.muscles)
    stim_column.push_back(static_cast<std::size_t>(
        std::find(columns.begin(), columns.end(), m.name + "_stim") - columns.begin()));
  TransferResult result;
  result.eps = eps;
  result.eps.model = to.name;
  result.eps.criterion = "transfer";
  result.angle_error_deg.assign(settings.iterations, {});
  for (std::size_t e = 0; e < result.eps.equilibria.size(); ++e) {
    EquilibriumPoint& p = result.eps.equilibria[e];
    const std::string ctx = "transfer: equilibria[" + std::to_string(e) + "]";
    ModelProtocol run;
    run.start_posture = modelPosture(to, p.posture_deg, ctx);
    run.duration_s = run.dt_out_s = eps.t1_s;
    run.integrator = settings.integrator;
    run.gravity = eps.gravity;
    run.initial_activation = InitialActivation::kSteady;
    std::vector<double> stim, lambda;
    for (std::size_t i = 0; i < to.muscles.size(); ++i) {
      const MuscleParameters& a = from_muscles.at(source[i]);
      const MuscleParameters& b = to_muscles.at(i);
      stim.push_back(p.stimulation.at(to.muscles[i].name));
      lambda.push_back(p.lambda_m.at(to.muscles[i].name) * (b.l_CEopt + b.l_SEE0) /
                       (a.l_CEopt + a.l_SEE0));
    }
    for (int k = 0; k < settings.iterations; ++k) {
      run.controllers.clear();
      for (std::size_t i = 0; i < to.muscles.size(); ++i)
        run.controllers.push_back(hybrid(stim[i], lambda[i], settings));
      std::vector<double> end;
      const SimulationStats stats = runModel(
          to, to_muscles, run, [&](const std::vector<double>& row) { end = row; });
      if (stats.failed)
        throw SimulationError(
            "transfer to " + to.source + ", " + ctx + ": " + stats.failure,
            stats.simulated_time_s);
      for (std::size_t i = 0; i < stim.size(); ++i) stim[i] = end[stim_column[i]];
      double error = 0, fastest = 0;
      for (int c : freeCoordinates(to)) {
        const auto q = static_cast<std::size_t>(c);
        const std::string& name = to.coordinates[q].name;
        p.achieved_posture_deg[name] = end[1 + 2 * q];
        error = std::max(error, std::fabs(end[1 + 2 * q] - p.posture_deg.at(name)));
        if (std::fabs(end[2 + 2 * q]) > std::fabs(fastest)) fastest = end[2 + 2 * q];
      }
      p.achieved_speed_deg_s = fastest;
      result.angle_error_deg[static_cast<std::size_t>(k)].push_back(error);
    }
    std::vector<std::string> names;
    for (const ModelMuscle& m : to.muscles) names.push_back(m.name);
    storeTransferred(names, stim, lambda, &p);
  }
  return result;
}

TransferResult transferEquilibria(const ArmModel& from, const EquilibriumSet& eps,
                                  const ArmModel& to, const TransferSettings& settings) {
  checkSettings(settings, eps);
  for (const ArmMuscle& m : to.muscles) {
    if (from.muscleIndex(m.id) < 0) {
      throw InputError(to.name + ": muscle " + m.id + " has no counterpart in " +
                       from.name);
    }
  }
  TransferResult result;
  result.eps = eps;
  result.eps.model = to.name;
  result.eps.criterion = "transfer";
  result.angle_error_deg.assign(settings.iterations, {});
  for (EquilibriumPoint& p : result.eps.equilibria) {
    std::vector<double> stim, lambda;
    for (const ArmMuscle& m : to.muscles) {
      const ArmMuscle& src = from.muscles[from.muscleIndex(m.id)];
      stim.push_back(p.stimulation.at(m.id));
      lambda.push_back(p.lambda_m.at(m.id) * lambdaScale(src, m));
    }
    for (int k = 0; k < settings.iterations; ++k) {
      ArmSetup setup;
      setup.gravity = eps.gravity;
      std::vector<double> activation;
      for (std::size_t i = 0; i < to.muscles.size(); ++i) {
        setup.controllers.push_back(hybrid(stim[i], lambda[i], settings));
        activation.push_back(
            steadyActivationState(to.muscles[i].params.activation, stim[i]));
      }
      const ArmSystem arm(to, setup);
      SimTK::State end;
      const SimulationStats stats = arm.run(
          arm.initialState(p.target_deg * kRadPerDeg, activation), settings.integrator,
          eps.t1_s, eps.t1_s, [&](const SimTK::State& s) { end = s; },
          SimTK::Stage::Velocity);  // only the end state is used
      if (stats.failed) {
        throw SimulationError("transfer to " + to.name + " at " +
                                  formatNumber(p.target_deg) + " deg: " + stats.failure,
                              stats.simulated_time_s);
      }
      arm.system().realize(end, SimTK::Stage::Dynamics);
      for (int i = 0; i < arm.muscleCount(); ++i)
        stim[i] = arm.muscle(i).outputs(end).stim.total;
      p.achieved_angle_deg = arm.angle(end) * kDegPerRad;
      p.achieved_speed_deg_s = arm.angularSpeed(end) * kDegPerRad;
      result.angle_error_deg[k].push_back(std::fabs(p.achieved_angle_deg - p.target_deg));
    }
    std::vector<std::string> ids;
    for (const ArmMuscle& m : to.muscles) ids.push_back(m.id);
    storeTransferred(ids, stim, lambda, &p);
  }
  return result;
}

}  // namespace ehtm
