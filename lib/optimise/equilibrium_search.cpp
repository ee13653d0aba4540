#include "optimise/equilibrium_search.h"

#include "common/interrupt.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <mutex>
#include <nlopt.hpp>
#include <optional>

#include "common/input_error.h"
#include "common/simulation_error.h"
#include "common/units.h"
#include "muscle/activation_dynamics.h"
#include "muscle/initial_equilibrium.h"
#include "optimise/multi_start.h"
#include "optimise/static_arm.h"

namespace ehtm {

const EnumNames<Criterion>& criterionNames() {
  static const EnumNames<Criterion> names{{"stiffness", Criterion::kStiffness},
                                          {"effort", Criterion::kEffort}};
  return names;
}

const char* criterionName(Criterion c) {
  return criterionNames().name(c);
}

const EnumNames<Disturbance>& disturbanceNames() {
  static const EnumNames<Disturbance> names{{"torque", Disturbance::kElbowTorque},
                                            {"hand-force", Disturbance::kHandForce}};
  return names;
}

const FieldTable<SearchOptions>& searchTable() {
  using O = SearchOptions;
  static const FieldTable<O> table = [] {
    FieldTable<O> t(
        "Optimisation",
        "How the equilibria are found (paper section 2.4): the `optimisation` "
        "block of the Kistemaker protocol; the options of `ehtm optimise`.");
    t.choice("criterion", &O::criterion, criterionNames(),
             "effort (Eq. 12) or stiffness (Eq. 13)")
        .integer("seed", &O::seed, Range::from(0, 4294967295.0),
                 "seed of the random starting points (angle i uses seed + i)")
        .integer("starts", &O::starts, Range::from(0, 1000),
                 "random starting points per angle, besides a fixed one")
        .number("t1_s", &O::t1_s, "s", Range::from(0.01, 100),
                "time at which the posture is checked (Eqs. 10, 11)")
        .number("eps_angle_deg", &O::eps_angle_deg, "deg", Range::positive(),
                "allowed abs(phi(t1) - target) (Eq. 10)")
        .number("eps_speed_deg_s", &O::eps_speed_deg_s, "deg/s", Range::positive(),
                "allowed abs(dphi/dt(t1)) (Eq. 11)")
        .boolean("gravity", &O::gravity, "with gravity (off: the horizontal plane)")
        .choice(
            "disturbance", &O::disturbance, disturbanceNames(),
            "torque (about the elbow, + flexion) or hand-force (at the hand, anterior)")
        .number("disturbance_size", &O::disturbance_size, "N m or N", Range::any(),
                "size of the disturbance")
        .number("disturbance_duration_s", &O::disturbance_duration_s, "s",
                Range::from(0.001, 100), "held after t1");
    return t;
  }();
  return table;
}

namespace {

constexpr double kTorqueTolerance = 1e-6;  // N m, the balance (equality constraint)

struct Problem {
  const ArmModel* model;
  const StaticArm* arm;
  const SearchOptions* options;
  std::vector<int> group_of_muscle;  ///< index into the group vector
  std::vector<int> free_groups;      ///< groups that are variables, in order
  std::vector<double> fixed_value;   ///< per group: its fixed stimulation, or -1
  std::atomic<long> evaluations{0}, failures{0};  // the starts run in parallel
  /// Unique over the program's life (a later problem may reuse this address).
  const unsigned long long id = [] {
    static std::atomic<unsigned long long> next{0};
    return ++next;
  }();

  std::vector<double> groupStim(const double* x) const {
    std::vector<double> u = fixed_value;
    for (std::size_t k = 0; k < free_groups.size(); ++k)
      u[free_groups[k]] = std::clamp(x[k], 0.0, 1.0);
    return u;
  }
  std::vector<double> muscleStim(const double* x) const {
    const std::vector<double> u = groupStim(x);
    std::vector<double> s;
    for (int g : group_of_muscle) s.push_back(u[g]);
    return s;
  }

  /// The arm's balance at x, or nothing where a muscle is slack. COBYLA asks
  /// for the objective and then the constraint at each point: the second
  /// call takes the first's fibre equilibria, and each point's roots start
  /// from the last point's fibre lengths. Both are a start's own, kept on
  /// its thread (the starts run in parallel) and cleared as it begins, so
  /// that no start sees another's and the result does not depend on the
  /// thread count.
  struct StartState {
    unsigned long long problem = 0;
    std::vector<double> last_x;
    std::optional<StaticBalance> last;
    std::vector<double> hints;
  };
  static StartState& startState() {
    thread_local StartState s;
    return s;
  }
  /// At each start's beginning (on its thread): nothing carried from the last start.
  void beginStart() const { startState() = StartState{}; }
  const std::optional<StaticBalance>& at(unsigned n, const double* x) const {
    StartState& s = startState();
    if (s.problem != id || !std::equal(x, x + n, s.last_x.begin(), s.last_x.end())) {
      if (s.problem != id) s.hints.clear();
      s.problem = id;
      s.last_x.assign(x, x + n);
      try {
        s.last = arm->balance(muscleStim(x), options->gravity, &s.hints);
      } catch (const NoFibreEquilibrium&) {
        s.last.reset();
      }
    }
    return s.last;
  }
};

double objective(unsigned n, const double* u, double*, void* data) {
  auto* p = static_cast<Problem*>(data);
  ++p->evaluations;
  if (p->options->criterion == Criterion::kEffort) {
    double sum = 0;
    for (double s : p->muscleStim(u)) sum += s;
    return sum;
  }
  const std::optional<StaticBalance>& b = p->at(n, u);
  if (!b) {  // a slack muscle: a penalty, not an end
    ++p->failures;
    return 1e6;
  }
  return -b->stiffness_N_m_per_rad;
}

double balance(unsigned n, const double* u, double*, void* data) {
  auto* p = static_cast<Problem*>(data);
  const std::optional<StaticBalance>& b = p->at(n, u);
  if (!b) {
    ++p->failures;
    return 1e3;
  }
  return b->torque_N_m;
}

TargetResult searchAngle(const ArmModel& model, double angle_deg, unsigned seed,
                         const SearchOptions& options, int start_threads,
                         std::mutex& print_mutex,
                         std::chrono::steady_clock::time_point start) {
  TargetResult r;
  const StaticArm arm(model, angle_deg * kRadPerDeg);
  const std::vector<std::string> groups = model.groups();
  Problem problem{&model, &arm, &options, {}, {}, {}};
  for (const ArmMuscle& m : model.muscles) {
    problem.group_of_muscle.push_back(static_cast<int>(
        std::find(groups.begin(), groups.end(), m.group) - groups.begin()));
  }
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const auto fixed = options.fixed_groups.find(groups[g]);
    problem.fixed_value.push_back(fixed == options.fixed_groups.end() ? -1.0
                                                                      : fixed->second);
    if (fixed == options.fixed_groups.end())
      problem.free_groups.push_back(static_cast<int>(g));
  }
  const unsigned n = static_cast<unsigned>(problem.free_groups.size());
  char where[32];
  std::snprintf(where, sizeof where, "[%5.1f deg]", angle_deg);
  const MultiStartProblem search{
      n,
      [&](nlopt::opt& opt) {
        problem.beginStart();
        opt.set_min_objective(objective, &problem);
        opt.add_equality_constraint(balance, &problem, kTorqueTolerance);
      },
      [&](const std::vector<double>& u) {
        const double residual = std::fabs(balance(n, u.data(), nullptr, &problem));
        return std::pair{objective(n, u.data(), nullptr, &problem), residual};
      },
      where, "|torque| [N m]"};
  const std::vector<double> best_u =
      multiStart(search, seed, options, start_threads, print_mutex, start);
  r.evaluations = problem.evaluations;
  r.failures = problem.failures;
  if (best_u.empty()) {
    r.error =
        "no start reached the torque balance at " + formatNumber(angle_deg) + " deg";
    return r;
  }
  EquilibriumPoint& p = r.point;
  p.target_deg = angle_deg;
  const std::vector<double> stim = problem.muscleStim(best_u.data());
  const std::vector<double> lambda = arm.fibreLengths(stim);
  const std::vector<double> u = problem.groupStim(best_u.data());
  for (std::size_t g = 0; g < groups.size(); ++g) p.group_stimulation[groups[g]] = u[g];
  for (std::size_t i = 0; i < model.muscles.size(); ++i) {
    p.stimulation[model.muscles[i].id] = stim[i];
    p.lambda_m[model.muscles[i].id] = lambda[i];
  }
  p.static_stiffness_N_m_per_rad = arm.stiffness(stim, options.gravity);
  r.verified = verifyEquilibrium(model, options, &p);
  r.simulations = 1;
  return r;
}

}  // namespace

bool verifyEquilibrium(const ArmModel& model, const SearchOptions& options,
                       EquilibriumPoint* p) {
  const std::vector<double> stim = perMuscle(p->stimulation, model, "equilibrium");
  std::vector<PiecewiseLinear> curves;
  std::vector<double> activation;
  for (std::size_t i = 0; i < stim.size(); ++i) {
    curves.push_back(PiecewiseLinear::constant(stim[i]));
    activation.push_back(
        steadyActivationState(model.muscles[i].params.activation, stim[i]));
  }
  ArmSetup setup = ArmSystem::openLoop(curves);
  setup.gravity = options.gravity;
  ExternalLoad load;
  if (options.disturbance == Disturbance::kHandForce) {
    // At the hand (forearm frame: 0.33 m distal along -y), pushing it into flexion.
    load.kind = ExternalLoad::Kind::kForearmForce;
    load.point_m = {0.0, -0.33, 0.0};
    load.direction = {1.0, 0.0, 0.0};
  }
  const double t1 = options.t1_s, t2 = t1 + options.disturbance_duration_s;
  load.schedule =
      PiecewiseLinear({{0, 0}, {t1, 0}, {t1, options.disturbance_size}}, "disturbance");
  setup.loads = {load};
  const ArmSystem arm(model, setup);
  double angle_t1 = 0, speed_t1 = 0, angle_t2 = 0;
  const SimulationStats stats = arm.run(
      arm.initialState(p->target_deg * kRadPerDeg, activation), options.integrator, t2,
      0.01,
      [&](const SimTK::State& s) {
        if (std::fabs(s.getTime() - t1) < 1e-9) {
          angle_t1 = arm.angle(s);
          speed_t1 = arm.angularSpeed(s);
        }
        angle_t2 = arm.angle(s);
      },
      SimTK::Stage::Velocity);
  p->achieved_angle_deg = angle_t1 * kDegPerRad;
  p->achieved_speed_deg_s = speed_t1 * kDegPerRad;
  p->disturbance_displacement_deg = (angle_t2 - angle_t1) * kDegPerRad;
  return !stats.failed &&
         std::fabs(p->achieved_angle_deg - p->target_deg) < options.eps_angle_deg &&
         std::fabs(p->achieved_speed_deg_s) < options.eps_speed_deg_s;
}

SearchReport findEquilibria(const ArmModel& model, const std::vector<double>& angles_deg,
                            const SearchOptions& options,
                            const std::string& angles_context) {
  const auto start = std::chrono::steady_clock::now();
  searchTable().validate(options, "optimisation");
  if (!(options.threads >= 1))
    throw outOfRange("optimisation", "threads", options.threads, "[1, inf)");
  validate(options.integrator, "optimisation: integrator");
  if (angles_deg.empty()) throw InputError(angles_context + ": no angle given");
  for (double a : angles_deg) {
    if (!(a * kRadPerDeg >= model.elbow.range_min_rad &&
          a * kRadPerDeg <= model.elbow.range_max_rad)) {
      throw outOfRange(angles_context, "angle", a,
                       "[" + formatNumber(model.elbow.range_min_rad * kDegPerRad) + ", " +
                           formatNumber(model.elbow.range_max_rad * kDegPerRad) +
                           "] deg (" + model.name + ")");
    }
  }
  const std::vector<std::string> groups = model.groups();
  for (const auto& [g, v] : options.fixed_groups) {
    if (std::find(groups.begin(), groups.end(), g) == groups.end()) {
      throw InputError("fixed group \"" + g + "\" is not a group of " + model.name);
    }
    if (!(v >= 0 && v <= 1)) throw outOfRange("fixed groups", g, v, "[0, 1]");
  }
  if (options.fixed_groups.size() >= groups.size()) {
    throw InputError("every group of " + model.name + " is fixed: nothing to optimise");
  }
  EquilibriumSet eps = equilibriumHeader(model.name, options);
  return searchTargets(
      angles_deg.size(), options, eps,
      [&](std::size_t i, unsigned seed, int start_threads, std::mutex& print) {
        return searchAngle(model, angles_deg[i], seed, options, start_threads, print,
                           start);
      },
      start);
}

}  // namespace ehtm
