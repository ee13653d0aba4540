#include "optimise/model_equilibrium.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <nlopt.hpp>
#include <random>
#include <thread>

#include "common/field_table.h"
#include "common/input_error.h"
#include "common/interrupt.h"
#include "common/simulation_error.h"
#include "common/units.h"
#include "multibody/model_run.h"
#include "muscle/initial_equilibrium.h"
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
  long evaluations = 0, failures = 0;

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

struct PostureResult {
  EquilibriumPoint point;
  long evaluations = 0, failures = 0, simulations = 0;
  bool verified = false;
  std::string error;
  std::exception_ptr exception;
};

PostureResult searchPosture(const MultibodyModel& model,
                            const std::vector<MuscleParameters>& muscles,
                            const NamedPosture& named, const std::vector<double>& q,
                            unsigned seed, const SearchOptions& options,
                            std::mutex& print_mutex,
                            std::chrono::steady_clock::time_point start) {
  PostureResult r;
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
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> best_x;
  const std::string where = "[" + postureText(named) + "]";
  for (int k = 0; k <= options.starts; ++k) {
    std::vector<double> x(n, 0.3);
    if (k > 0)
      for (double& v : x) v = unit(rng);
    nlopt::opt opt(nlopt::LN_COBYLA, n);
    opt.set_lower_bounds(std::vector<double>(n, 0.0));
    opt.set_upper_bounds(std::vector<double>(n, 1.0));
    opt.set_min_objective(objective, &problem);
    opt.add_equality_mconstraint(balance, &problem,
                                 std::vector<double>(constraints, kForceTolerance));
    opt.set_xtol_rel(1e-7);
    opt.set_maxeval(3000);
    double value = 0;
    try {
      opt.optimize(x, value);
    } catch (const std::exception&) {
      // COBYLA ends with roundoff or a limit: x holds its last point; judged below.
    }
    checkInterrupt();  // between starts: NLopt would swallow it inside
    const double residual = largestImbalance(problem, x);
    const double v = objective(n, x.data(), nullptr, &problem);
    if (residual < 1e-4 && v < best) {
      best = v;
      best_x = x;
    }
    if (!options.quiet) {
      std::lock_guard<std::mutex> lock(print_mutex);
      std::fprintf(stderr,
                   "  %s start %d/%d: objective %.6g, largest imbalance %.2e, best "
                   "%.6g, %ld evaluations, %.2f s\n",
                   where.c_str(), k + 1, options.starts + 1, v, residual, best,
                   problem.evaluations,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
                       .count());
    }
  }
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

std::vector<NamedPosture> readPostureList(const std::string& path,
                                          const MultibodyModel& model) {
  const nlohmann::json j = readJsonFile(path);
  if (!j.is_array() || j.empty() || j.size() > kMaxEquilibriumPostures)
    throw InputError(path + ": expected a JSON list of 1 to " +
                     std::to_string(kMaxEquilibriumPostures) +
                     " postures (objects of coordinate values), got " +
                     (j.is_array() ? std::to_string(j.size()) + " entries"
                                   : std::string(j.type_name())));
  std::vector<NamedPosture> postures;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string ctx = path + ": posture " + std::to_string(i);
    if (!j[i].is_object())
      throw InputError(ctx + ": expected an object of coordinate values, got " +
                       std::string(j[i].type_name()));
    NamedPosture p;
    for (const auto& [name, value] : j[i].items()) p[name] = jsonNumber(value, ctx, name);
    modelPosture(model, p, ctx);
    postures.push_back(p);
  }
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

  std::vector<PostureResult> results(postures.size());
  std::mutex print_mutex, next_mutex;
  std::size_t next = 0;
  std::vector<std::thread> pool;
  const int threads =
      std::max(1, std::min<int>(options.threads, static_cast<int>(postures.size())));
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&] {
      for (;;) {
        std::size_t i;
        {
          std::lock_guard<std::mutex> lock(next_mutex);
          if (next >= postures.size()) return;
          i = next++;
        }
        try {
          results[i] = searchPosture(model, muscles, postures[i], q[i],
                                     options.seed + static_cast<unsigned>(i), options,
                                     print_mutex, start);
        } catch (...) {  // rethrown, as it was, on the calling thread
          results[i].exception = std::current_exception();
        }
      }
    });
  }
  for (std::thread& t : pool) t.join();

  SearchReport report;
  report.eps.model = model.name;
  report.eps.criterion = criterionName(options.criterion);
  report.eps.seed = options.seed;
  report.eps.t1_s = options.t1_s;
  report.eps.gravity = options.gravity;
  report.eps.eps_angle_deg = options.eps_angle_deg;
  report.eps.eps_speed_deg_s = options.eps_speed_deg_s;
  for (PostureResult& r : results) {
    if (r.exception) std::rethrow_exception(r.exception);
    if (!r.error.empty()) throw SimulationError(r.error);
    report.evaluations += r.evaluations;
    report.failures += r.failures;
    report.simulations += r.simulations;
    report.all_verified = report.all_verified && r.verified;
    report.eps.equilibria.push_back(r.point);
  }
  report.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace ehtm
