#include "optimise/model_equilibrium.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <nlopt.hpp>

#include "common/field_table.h"
#include "common/input_error.h"
#include "common/interrupt.h"
#include "common/simulation_error.h"
#include "common/units.h"
#include "multibody/model_run.h"
#include "muscle/initial_equilibrium.h"
#include "optimise/multi_start.h"
#include "optimise/static_model.h"

namespace ehtm {

namespace {

double unitScale(const Coordinate& c) {
  return c.kind == CoordinateKind::kRotational ? kRadPerDeg : 1.0;
}

constexpr double kForceTolerance = 1e-6;  // N m or N, the balance on each coordinate

struct Problem {
  const StaticModel* model;
  const SearchOptions* options;
  std::vector<int> free_muscles;    ///< muscles that are variables, in order
  std::vector<double> fixed_value;  ///< per muscle: its fixed stimulation, or -1
  std::atomic<long> evaluations{0}, failures{0};  // the starts run in parallel

  std::vector<double> stim(const double* x) const {
    std::vector<double> u = fixed_value;
    for (std::size_t k = 0; k < free_muscles.size(); ++k)
      u[static_cast<std::size_t>(free_muscles[k])] = std::clamp(x[k], 0.0, 1.0);
    return u;
  }
};

double objective(unsigned, const double* x, double*, void* data) {
  auto* p = static_cast<Problem*>(data);
  ++p->evaluations;
  const std::vector<double> u = p->stim(x);
  if (p->options->criterion == Criterion::kEffort) {
    double sum = 0;
    for (double s : u) sum += s;
    return sum;
  }
  try {
    return -p->model->weakestStiffness(u, p->options->gravity);
  } catch (const NoFibreEquilibrium&) {  // a slack muscle: a penalty, not an end
    ++p->failures;
    return 1e6;
  }
}

void balance(unsigned m, double* result, unsigned, const double* x, double*, void* data) {
  auto* p = static_cast<Problem*>(data);
  try {
    const std::vector<double> F = p->model->force(p->stim(x), p->options->gravity);
    for (unsigned i = 0; i < m; ++i) result[i] = F[i];
  } catch (const NoFibreEquilibrium&) {
    ++p->failures;
    for (unsigned i = 0; i < m; ++i) result[i] = 1e3;
  }
}

double largestImbalance(Problem& p, const std::vector<double>& x) {
  const auto m = static_cast<unsigned>(p.model->free().size());
  std::vector<double> F(m);
  balance(m, F.data(), 0, x.data(), nullptr, &p);
  double worst = 0;
  for (double f : F) worst = std::max(worst, std::fabs(f));
  return worst;
}

std::string postureText(const NamedPosture& p) {
  std::string s;
  for (const auto& [name, value] : p)
    s += (s.empty() ? "" : ", ") + name + " " + formatNumber(value);
  return s;
}

TargetResult searchPosture(const MultibodyModel& model,
                           const std::vector<MuscleParameters>& muscles,
                           const NamedPosture& named, const std::vector<double>& q,
                           unsigned seed, const SearchOptions& options, int start_threads,
                           std::mutex& print_mutex,
                           std::chrono::steady_clock::time_point start) {
  TargetResult r;
  MultibodyModel m = model;
  if (!options.gravity) m.gravity_m_s2 = {0, 0, 0};
  const SimbodyModel system(m);
  const StaticModel statics(system, muscles, q);
  Problem problem{&statics, &options, {}, {}};
  for (std::size_t i = 0; i < model.muscles.size(); ++i) {
    const auto fixed = options.fixed_groups.find(model.muscles[i].name);
    problem.fixed_value.push_back(fixed == options.fixed_groups.end() ? -1.0
                                                                      : fixed->second);
    if (fixed == options.fixed_groups.end())
      problem.free_muscles.push_back(static_cast<int>(i));
  }
  const auto n = static_cast<unsigned>(problem.free_muscles.size());
  const auto constraints = static_cast<unsigned>(statics.free().size());
  const std::string where = "[" + postureText(named) + "]";
  const MultiStartProblem search{
      n,
      [&](nlopt::opt& opt) {
        opt.set_min_objective(objective, &problem);
        opt.add_equality_mconstraint(balance, &problem,
                                     std::vector<double>(constraints, kForceTolerance));
      },
      [&](const std::vector<double>& x) {
        const double residual = largestImbalance(problem, x);
        return std::pair{objective(n, x.data(), nullptr, &problem), residual};
      },
      where, "largest imbalance"};
  const std::vector<double> best_x =
      multiStart(search, seed, options, start_threads, print_mutex, start);
  r.evaluations = problem.evaluations;
  r.failures = problem.failures;
  if (best_x.empty()) {
    r.error = "no start reached the balance of every free coordinate at " + where;
    return r;
  }
  EquilibriumPoint& p = r.point;
  p.posture_deg = named;
  const std::vector<double> stim = problem.stim(best_x.data());
  const std::vector<double> lambda = statics.fibreLengths(stim);
  for (std::size_t i = 0; i < model.muscles.size(); ++i) {
    p.stimulation[model.muscles[i].name] = stim[i];
    p.lambda_m[model.muscles[i].name] = lambda[i];
  }
  p.static_stiffness_N_m_per_rad = statics.weakestStiffness(stim, options.gravity);
  r.verified = verifyModelEquilibrium(model, muscles, options, &p);
  r.simulations = 1;
  return r;
}

void checkOptions(const MultibodyModel& model, const SearchOptions& options) {
  searchTable().validate(options, "optimisation");
  if (!(options.threads >= 1))
    throw outOfRange("optimisation", "threads", options.threads, "[1, inf)");
  validate(options.integrator, "optimisation: integrator");
  if (options.disturbance == Disturbance::kHandForce)
    throw InputError(
        "optimisation: field 'disturbance' = \"hand-force\" is the elbow's; on " +
        model.source + " the disturbance is a torque (force) on every free coordinate");
  for (const auto& [name, v] : options.fixed_groups) {
    if (std::none_of(model.muscles.begin(), model.muscles.end(),
                     [&](const ModelMuscle& m) { return m.name == name; }))
      throw InputError("fixed group \"" + name + "\" is not a muscle of " + model.source);
    if (!(v >= 0 && v <= 1)) throw outOfRange("fixed groups", name, v, "[0, 1]");
  }
  if (options.fixed_groups.size() >= model.muscles.size())
    throw InputError("every muscle of " + model.source +
                     " is fixed: nothing to optimise");
}

}  // namespace

std::vector<double> modelPosture(const MultibodyModel& model, const NamedPosture& p,
                                 const std::string& ctx) {
  const std::vector<int> free = freeCoordinates(model);
  std::vector<double> q;
  for (const Coordinate& c : model.coordinates) q.push_back(c.default_value);
  for (const auto& [name, value] : p) {
    const int c = model.coordinateIndex(name);
    if (c < 0)
      throw InputError(ctx + ": '" + name + "' is not a coordinate of " + model.source);
    if (std::find(free.begin(), free.end(), c) == free.end())
      throw InputError(ctx + ": coordinate '" + name + "' of " + model.source +
                       " is locked or follows a coupler: a posture names free "
                       "coordinates only");
    const Coordinate& k = model.coordinates[static_cast<std::size_t>(c)];
    const double scale = unitScale(k);
    if (!(value * scale >= k.range_min && value * scale <= k.range_max))
      throw outOfRange(ctx, name, value,
                       "[" + formatNumber(k.range_min / scale) + ", " +
                           formatNumber(k.range_max / scale) +
                           (scale == 1.0 ? "] m" : "] deg") +
                           " (its range in the model)");
    q[static_cast<std::size_t>(c)] = value * scale;
  }
  for (int c : free) {
    const std::string& name = model.coordinates[static_cast<std::size_t>(c)].name;
    if (!p.count(name))
      throw InputError(ctx + ": free coordinate '" + name + "' of " + model.source +
                       " has no value (a posture names every free coordinate)");
  }
  return q;
}

std::vector<NamedPosture> postureListFromJson(const nlohmann::json& j,
                                              const std::string& context,
                                              std::size_t min_size) {
  if (!j.is_array() || j.size() < min_size || j.size() > kMaxEquilibriumPostures)
    throw InputError(context + ": expected a JSON list of " + std::to_string(min_size) +
                     " to " + std::to_string(kMaxEquilibriumPostures) +
                     " postures (objects of coordinate values), got " +
                     (j.is_array() ? std::to_string(j.size()) + " entries"
                                   : std::string(j.type_name())));
  std::vector<NamedPosture> postures;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string ctx = context + ": posture " + std::to_string(i);
    if (!j[i].is_object())
      throw InputError(ctx + ": expected an object of coordinate values, got " +
                       std::string(j[i].type_name()));
    NamedPosture p;
    for (const auto& [name, value] : j[i].items()) p[name] = jsonNumber(value, ctx, name);
    postures.push_back(p);
  }
  return postures;
}

std::vector<NamedPosture> readPostureList(const std::string& path,
                                          const MultibodyModel& model) {
  const std::vector<NamedPosture> postures =
      postureListFromJson(readJsonFile(path), path);
  for (std::size_t i = 0; i < postures.size(); ++i)
    modelPosture(model, postures[i], path + ": posture " + std::to_string(i));
  return postures;
}

bool verifyModelEquilibrium(const MultibodyModel& model,
                            const std::vector<MuscleParameters>& muscles,
                            const SearchOptions& options, EquilibriumPoint* p) {
  const std::vector<int> free = freeCoordinates(model);
  ModelProtocol protocol;
  protocol.start_posture = modelPosture(model, p->posture_deg, "equilibrium");
  const double t1 = options.t1_s, t2 = t1 + options.disturbance_duration_s;
  const long n = std::max(1L, std::lround(t1 / 0.01));
  protocol.dt_out_s = t1 / static_cast<double>(n);
  protocol.duration_s = t2;
  protocol.integrator = options.integrator;
  protocol.gravity = options.gravity;
  protocol.initial_activation = InitialActivation::kSteady;
  for (const ModelMuscle& m : model.muscles) {
    ControllerParameters c;
    c.stim_open = PiecewiseLinear::constant(p->stimulation.at(m.name));
    protocol.controllers.push_back(c);
  }
  const PiecewiseLinear disturbance({{0, 0}, {t1, 0}, {t1, options.disturbance_size}},
                                    "disturbance");
  for (int c : free) protocol.loads.push_back({c, disturbance});
  std::vector<double> at_t1, at_end;
  const SimulationStats stats =
      runModel(model, muscles, protocol, [&](const std::vector<double>& row) {
        if (std::fabs(row[0] - t1) < 1e-9) at_t1 = row;
        at_end = row;
      });
  bool held = !stats.failed && !at_t1.empty();
  double fastest = 0, moved = 0;
  p->achieved_posture_deg.clear();
  for (int c : free) {
    if (at_t1.empty()) break;
    const auto k = static_cast<std::size_t>(c);
    const std::string& name = model.coordinates[k].name;
    const double value = at_t1[1 + 2 * k], speed = at_t1[2 + 2 * k];
    p->achieved_posture_deg[name] = value;
    held = held && std::fabs(value - p->posture_deg.at(name)) < options.eps_angle_deg &&
           std::fabs(speed) < options.eps_speed_deg_s;
    if (std::fabs(speed) > std::fabs(fastest)) fastest = speed;
    const double d = at_end[1 + 2 * k] - value;
    if (std::fabs(d) > std::fabs(moved)) moved = d;
  }
  p->achieved_speed_deg_s = fastest;
  p->disturbance_displacement_deg = moved;
  return held;
}

SearchReport findModelEquilibria(const MultibodyModel& model,
                                 const std::vector<MuscleParameters>& muscles,
                                 const std::vector<NamedPosture>& postures,
                                 const SearchOptions& options, const std::string& ctx) {
  const auto start = std::chrono::steady_clock::now();
  checkOptions(model, options);
  if (postures.empty()) throw InputError(ctx + ": no posture given");
  std::vector<std::vector<double>> q;
  for (std::size_t i = 0; i < postures.size(); ++i)
    q.push_back(modelPosture(model, postures[i], ctx + ": posture " + std::to_string(i)));

  EquilibriumSet eps = equilibriumHeader(model.name, options);
  eps.eps_angle_deg = options.eps_angle_deg;
  eps.eps_speed_deg_s = options.eps_speed_deg_s;
  return searchTargets(
      postures.size(), options, eps,
      [&](std::size_t i, unsigned seed, int start_threads, std::mutex& print) {
        return searchPosture(model, muscles, postures[i], q[i], seed, options,
                             start_threads, print, start);
      },
      start);
}

}  // namespace ehtm
