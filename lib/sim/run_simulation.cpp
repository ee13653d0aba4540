#include "sim/run_simulation.h"

#include "common/interrupt.h"
#include "common/simulation_error.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <memory>
#include <stdexcept>
#include <vector>

#include "common/cubic_hermite.h"
#include "common/input_error.h"
#include "ode/dormand_prince.h"
#include "ode/rosenbrock_w.h"

namespace ehtm {

namespace {

bool allFinite(const SimTK::Vector& v) {
  for (int i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

// One end of an integrator step (plain vectors: the interpolation between
// two ends runs for every output, and SimTK::Vector's elements are function
// calls).
struct StepEnd {
  double t{};
  std::vector<double> y, ydot;
  void take(const SimTK::State& s) {
    t = s.getTime();
    const SimTK::Vector& Y = s.getY();
    const SimTK::Vector& Ydot = s.getYDot();
    y.resize(Y.size());
    ydot.resize(Y.size());
    for (int i = 0; i < Y.size(); ++i) {
      y[i] = Y[i];
      ydot[i] = Ydot[i];
    }
  }
};

// Cubic Hermite interpolation between two step ends at t: the components
// `which` (all if empty) into values, in that order.
void hermite(const StepEnd& a, const StepEnd& b, double t, const std::vector<int>& which,
             std::vector<double>& values) {
  const CubicHermite p(b.t - a.t, (t - a.t) / (b.t - a.t));
  const std::size_t n = which.empty() ? a.y.size() : which.size();
  values.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = which.empty() ? k : static_cast<std::size_t>(which[k]);
    values[k] = p.value(a.y[i], a.ydot[i], b.y[i], b.ydot[i]);
  }
}

// The components `which` (all if empty) of a state's y.
void pick(const SimTK::Vector& y, const std::vector<int>& which,
          std::vector<double>& values) {
  const int n = which.empty() ? y.size() : static_cast<int>(which.size());
  values.resize(n);
  for (int k = 0; k < n; ++k) values[k] = y[which.empty() ? k : which[k]];
}

// An integration failure: the only kind of exception that ends a run as a
// failed simulation (everything else propagates: bad input, bugs).
class IntegrationFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Runs a step of the integrator's own work; what it throws is an integration
// failure, except an input error (a configuration found unusable).
template <class F>
void integrate(F f) {
  try {
    f();
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw IntegrationFailure(e.what());
  }
}

// What the run loop needs of an integrator: steps that end at a breakpoint
// at the latest, the state after each (realized to Acceleration), and a
// restart after a breakpoint changed the state.
class Stepper {
 public:
  virtual ~Stepper() = default;
  virtual void initialize(const SimTK::State& s) = 0;
  /// One step, ending at t_break at the latest. False if no step was taken
  /// (the start of an interval).
  virtual bool step(double t_break) = 0;
  /// The state after the last step: its time, y and discrete state (realized
  /// to Acceleration unless the stepper uses a direct right-hand side).
  virtual const SimTK::State& state() const = 0;
  /// The same state realized to at least `stage`, for an output.
  virtual const SimTK::State& outputState(SimTK::Stage stage) = 0;
  /// The time, y and f after the last step.
  virtual void takeEnd(StepEnd& end) const = 0;
  /// The state at a breakpoint, for the breakpoint hook to change; then
  /// restart() with the lowest stage it changed.
  virtual SimTK::State& stateAtBreakpoint() = 0;
  virtual void restart(SimTK::Stage changed) = 0;
  virtual double time() const = 0;
  virtual long steps() const = 0;
  virtual long realizations() const = 0;
};

// One of Simbody's integrators, stepped one internal step at a time.
class SimbodyStepper final : public Stepper {
 public:
  SimbodyStepper(const SimTK::System& system, const IntegratorSettings& settings)
      : system_(system), integ_(makeIntegrator(system, settings)) {
    integ_->setReturnEveryInternalStep(true);
    // Never step past a breakpoint and interpolate back: CPodes would
    // otherwise leave its advanced state beyond the breakpoint, where the new
    // schedule must start. Outputs are interpolated by the run loop.
    integ_->setAllowInterpolation(false);
  }
  void initialize(const SimTK::State& s) override {
    integ_->initialize(s);
    system_.realize(integ_->getState(), SimTK::Stage::Acceleration);
  }
  bool step(double t_break) override {
    const double before = integ_->getTime();
    const auto status = integ_->stepTo(t_break, t_break);
    if (status == SimTK::Integrator::EndOfSimulation) {
      throw IntegrationFailure("the integrator ended the simulation early");
    }
    if (!allFinite(integ_->getState().getY()))
      throw IntegrationFailure("the state is no longer finite");
    if (integ_->getTime() <= before) return false;
    system_.realize(integ_->getState(), SimTK::Stage::Acceleration);
    return true;
  }
  const SimTK::State& state() const override { return integ_->getState(); }
  const SimTK::State& outputState(SimTK::Stage) override { return integ_->getState(); }
  void takeEnd(StepEnd& end) const override { end.take(integ_->getState()); }
  SimTK::State& stateAtBreakpoint() override { return integ_->updAdvancedState(); }
  void restart(SimTK::Stage changed) override {
    integ_->reinitialize(changed, false);
    system_.realize(integ_->getState(), SimTK::Stage::Acceleration);
  }
  double time() const override { return integ_->getTime(); }
  long steps() const override { return integ_->getNumStepsTaken(); }
  long realizations() const override { return integ_->getNumRealizations(); }

 private:
  const SimTK::System& system_;
  std::unique_ptr<SimTK::Integrator> integ_;
};

// The project's one-step methods (ode/): the Rosenbrock-W method and the
// Dormand-Prince method, over the system's realizations or, for
// dormand_prince, over its direct right-hand side (RunHooks::direct). One
// State serves the trial stages (realizing) and holds the accepted point
// between steps. After each accepted step it is set there and
//   realizing: realized to Acceleration (f for the next step's first stage,
//     and the delay lines' samples), and its auto-update discrete variables
//     (the controllers' histories) swapped in, as Simbody's integrators do;
//   direct: f is the method's last stage (first same as last) or evaluated,
//     the direct side records the samples, and nothing is realized unless an
//     output needs it;
// so that trial stages only ever read the accepted history.
class OdeStepper final : public Stepper, private OdeRightHandSide {
 public:
  OdeStepper(const SimTK::System& system, const IntegratorSettings& settings,
             const RunHooks& hooks)
      : system_(system),
        settings_(settings),
        groups_(hooks.jacobian_groups),
        tensions_(hooks.jacobian_tensions),
        direct_(hooks.direct),
        use_direct_(settings.kind == IntegratorKind::kDormandPrince &&
                    hooks.direct.prepare && hooks.direct.derivative &&
                    hooks.direct.accept),
        base_tension_(tensions_.size()),
        gain_(tensions_.size()) {}

  void initialize(const SimTK::State& s) override {
    state_ = s;
    const int n = state_.getNY();
    if (settings_.kind == IntegratorKind::kRosenbrockW) {
      RosenbrockWOptions o;
      o.accuracy = settings_.accuracy;
      o.max_step_s = settings_.max_step_s;
      o.fixed_step_s = settings_.fixed_step_s;
      method_ = std::make_unique<RosenbrockW>(n, o);
    } else {
      OdeOptions o;
      o.accuracy = settings_.accuracy;
      o.max_step_s = settings_.max_step_s;
      o.fixed_step_s = settings_.fixed_step_s;
      method_ = std::make_unique<DormandPrince>(n, o);
    }
    y_.resize(n);
    f_.resize(n);
    y_new_.resize(n);
    work_.resize(n);
    perturbed_.resize(n);
    if (groups_.empty()) {  // every column alone, every row
      for (int c = 0; c < n; ++c) groups_.push_back({{c}, {{}}});
    }
    startAt(nullptr);
  }
  bool step(double t_break) override {
    double t_new = 0;
    try {
      t_new = method_->step(*this, t_, y_, f_, t_break, y_new_);
    } catch (const StepFailure& e) {
      throw IntegrationFailure(e.what());
    }
    state_.setTime(t_new);
    setY(y_new_);
    if (use_direct_) {
      const Eigen::VectorXd* extension = method_->continuousExtensionTerm();
      realizations_ += direct_.accept(state_, t_new, y_new_.data(),
                                      extension ? extension->data() : nullptr);
    }
    startAt(method_->derivativeAtEnd());
    return true;
  }
  const SimTK::State& state() const override { return state_; }
  const SimTK::State& outputState(SimTK::Stage stage) override {
    if (use_direct_) system_.realize(state_, stage);
    return state_;
  }
  void takeEnd(StepEnd& end) const override {
    end.t = t_;
    end.y.assign(y_.data(), y_.data() + y_.size());
    end.ydot.assign(f_.data(), f_.data() + f_.size());
  }
  SimTK::State& stateAtBreakpoint() override { return state_; }
  void restart(SimTK::Stage) override {
    method_->restart();
    startAt(nullptr);
  }
  double time() const override { return t_; }
  long steps() const override { return method_ ? method_->counts().steps : 0; }
  long realizations() const override { return realizations_; }

 private:
  void setY(const Eigen::VectorXd& y) {
    SimTK::Vector& Y = state_.updY();
    for (int i = 0; i < Y.size(); ++i) Y[i] = y[i];
  }
  // Takes t, y and f at the accepted point the state holds (f_end: f there
  // from the method, if it has it and the direct side is used).
  void startAt(const Eigen::VectorXd* f_end) {
    t_ = state_.getTime();
    const SimTK::Vector& Y = state_.getY();
    for (int i = 0; i < Y.size(); ++i) y_[i] = Y[i];
    if (use_direct_) {
      direct_.prepare(state_);
      at_accepted_ = true;
      if (f_end != nullptr) {
        f_ = *f_end;
      } else if (!derivative(t_, y_, f_)) {
        throw IntegrationFailure("the right-hand side cannot be evaluated at the state");
      }
    } else {
      ++realizations_;
      at_accepted_ = true;
      system_.realize(state_, SimTK::Stage::Acceleration);
      state_.autoUpdateDiscreteVariables();
      const SimTK::Vector& Ydot = state_.getYDot();
      for (int i = 0; i < Ydot.size(); ++i) f_[i] = Ydot[i];
    }
    if (!y_.allFinite() || !f_.allFinite())
      throw IntegrationFailure("the state is no longer finite");
  }
  // f at a trial point: the state's y and time changed, the rest as accepted.
  bool derivative(double t, const Eigen::VectorXd& y, Eigen::VectorXd& ydot) override {
    at_accepted_ = false;
    ++realizations_;
    if (use_direct_) {
      try {
        return direct_.derivative(t, y.data(), ydot.data());
      } catch (const InputError&) {
        throw;
      } catch (const std::exception&) {
        return false;  // out of the model's domain: a smaller step
      }
    }
    state_.setTime(t);
    setY(y);
    try {
      system_.realize(state_, SimTK::Stage::Acceleration);
    } catch (const InputError&) {
      throw;
    } catch (const std::exception&) {
      return false;  // out of the model's domain: a smaller step
    }
    const SimTK::Vector& Ydot = state_.getYDot();
    for (int i = 0; i < Ydot.size(); ++i) ydot[i] = Ydot[i];
    return true;
  }
  // Forward differences, a group of columns per evaluation; each column
  // fills the rows it claims (all if none listed).
  void jacobian(double t, const Eigen::VectorXd& y, const Eigen::VectorXd& f0,
                Eigen::MatrixXd& A) override {
    A.setZero();
    if (!tensions_.empty()) {
      // The base point's tensions and gains (after a rejected step the state
      // holds a trial stage: evaluate the base again).
      if (!at_accepted_ && !derivative(t, y, work_))
        throw IntegrationFailure("the right-hand side cannot be evaluated at the state");
      for (std::size_t i = 0; i < tensions_.size(); ++i) {
        base_tension_[i] = tensions_[i].tension(state_);
        gain_[i] = tensions_[i].gains(state_);
      }
    }
    for (const JacobianGroup& g : groups_) {
      Eigen::VectorXd& yp = perturbed_;
      yp = y;
      for (int c : g.columns) yp[c] += differenceStep(y[c]);
      if (!derivative(t, yp, work_) || !work_.allFinite())
        throw IntegrationFailure(
            "the right-hand side cannot be evaluated near the state");
      for (std::size_t j = 0; j < g.columns.size(); ++j) {
        const int c = g.columns[j];
        const double inv = 1.0 / (yp[c] - y[c]);
        if (g.rows[j].empty()) {
          A.col(c) = (work_ - f0) * inv;
        } else {
          for (int r : g.rows[j]) A(r, c) = (work_[r] - f0[r]) * inv;
        }
      }
      for (std::size_t i = 0; i < tensions_.size(); ++i) {
        const JacobianTension& e = tensions_[i];
        for (int c : g.columns) {
          if (std::find(e.columns.begin(), e.columns.end(), c) == e.columns.end())
            continue;
          const double change = e.tension(state_) - base_tension_[i];
          for (std::size_t k = 0; k < e.rows.size(); ++k)
            A(e.rows[k], c) = gain_[i][k] * change / (yp[c] - y[c]);
        }
      }
    }
  }
  static double differenceStep(double y) { return 1e-7 * std::max(1.0, std::fabs(y)); }

  const SimTK::System& system_;
  IntegratorSettings settings_;
  std::vector<JacobianGroup> groups_;
  std::vector<JacobianTension> tensions_;
  DirectRightHandSide direct_;
  bool use_direct_;
  std::vector<double> base_tension_;
  std::vector<std::vector<double>> gain_;
  bool at_accepted_{false};
  SimTK::State state_;
  std::unique_ptr<OdeMethod> method_;
  double t_{};
  Eigen::VectorXd y_, f_, y_new_, work_, perturbed_;
  long realizations_{};
};

std::unique_ptr<Stepper> makeStepper(const SimTK::System& system,
                                     const IntegratorSettings& settings,
                                     const RunHooks& hooks) {
  if (settings.kind == IntegratorKind::kRosenbrockW ||
      settings.kind == IntegratorKind::kDormandPrince)
    return std::make_unique<OdeStepper>(system, settings, hooks);
  return std::make_unique<SimbodyStepper>(system, settings);
}

bool sameTime(double a, double b) {
  return std::fabs(a - b) <= 1e-12 * std::max(1.0, std::fabs(a));
}

}  // namespace

std::vector<JacobianGroup> ownStateGroups(const std::vector<std::vector<int>>& own) {
  std::size_t most = 0;
  for (const std::vector<int>& mine : own) most = std::max(most, mine.size());
  std::vector<JacobianGroup> groups;
  for (std::size_t k = 0; k < most; ++k) {
    JacobianGroup g;
    for (const std::vector<int>& mine : own) {
      if (k >= mine.size()) continue;
      g.columns.push_back(mine[k]);
      g.rows.push_back(mine);
    }
    groups.push_back(g);
  }
  return groups;
}

SimulationStats runSimulation(const SimTK::MultibodySystem& system,
                              const SimTK::State& initial, const ScheduleClock& clock,
                              const IntegratorSettings& settings, double end_time_s,
                              double dt_out_s, const OutputCallback& out,
                              const RunHooks& hooks) {
  const auto start = std::chrono::steady_clock::now();
  SimulationStats stats;
  IntegratorSettings limited = settings;
  limited.accuracy = settings.accuracyFor(clock.delayedFeedback());
  stats.accuracy = limited.accuracy;
  if (clock.maxStep() > 0) {  // the delay line's contract (ScheduleClock::limitStep)
    limited.max_step_s = settings.max_step_s > 0
                             ? std::min(settings.max_step_s, clock.maxStep())
                             : clock.maxStep();
  }
  const double t0 = initial.getTime();
  const double rows = std::ceil((end_time_s - t0) / dt_out_s - 1e-9) + 1;
  if (!(rows * static_cast<double>(std::max(hooks.output_values, 1L)) <=
        kMaxOutputValues)) {
    throw InputError("output grid: dt_out_s = " + formatNumber(dt_out_s) + " s over " +
                     formatNumber(end_time_s - t0) + " s gives " + formatNumber(rows) +
                     " rows of " + std::to_string(std::max(hooks.output_values, 1L)) +
                     " numbers, more than the " + formatNumber(kMaxOutputValues) +
                     " a run may output (a coarser dt_out_s, or a shorter run)");
  }
  if (settings.fixed_step_s > 0 && !((end_time_s - t0) / settings.fixed_step_s <=
                                     static_cast<double>(settings.max_steps))) {
    throw InputError(
        "integrator: field 'fixed_step_s' = " + formatNumber(settings.fixed_step_s) +
        " s needs " + formatNumber((end_time_s - t0) / settings.fixed_step_s) +
        " steps for " + formatNumber(end_time_s - t0) +
        " s, more than max_steps = " + std::to_string(settings.max_steps));
  }
  const auto integ = makeStepper(system, limited, hooks);
  const long n_out = static_cast<long>(rows) - 1;
  long k = 1;  // next output index
  const auto outputTime = [&](long i) { return std::min(t0 + i * dt_out_s, end_time_s); };
  std::vector<double> values;  // a state output's components
  // An output of the state the integrator holds.
  const auto emit = [&] {
    if (hooks.state_output) {
      const SimTK::State& s = integ->state();
      pick(s.getY(), hooks.state_output_indices, values);
      hooks.state_output(s.getTime(), values);
    } else {
      const SimTK::State* s = nullptr;
      integrate([&] { s = &integ->outputState(hooks.output_stage); });
      out(*s);
    }
  };
  try {
    SimTK::State s0 = initial;
    clock.setActiveTime(s0, t0);
    integrate([&] { integ->initialize(s0); });
    emit();

    SimTK::State scratch = integ->state();  // the one copy; reused for every output
    StepEnd previous, current;
    integ->takeEnd(previous);
    SimTK::Vector y_out(static_cast<int>(previous.y.size()));
    const std::vector<int> all;

    while (k <= n_out) {
      const double t_break =
          std::min(clock.nextBreakpoint(integ->time(), false), end_time_s);
      bool stepped = false;
      integrate([&] { stepped = integ->step(t_break); });
      checkInterrupt();
      if (integ->steps() > settings.max_steps) {
        throw IntegrationFailure(
            "more than max_steps = " + std::to_string(settings.max_steps) +
            " steps (the integrator's bound on work)");
      }
      if (settings.max_wall_s > 0 &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
                  .count() > settings.max_wall_s) {
        throw IntegrationFailure("longer than max_wall_s = " +
                                 formatNumber(settings.max_wall_s) + " s of wall time");
      }
      if (!stepped) continue;  // start of an interval: no step taken
      const SimTK::State& s = integ->state();
      integ->takeEnd(current);
      const bool at_break = sameTime(current.t, t_break) && t_break < end_time_s;
      // Outputs inside the step (and at its end unless a switch happens there).
      for (; k <= n_out; ++k) {
        const double t = outputTime(k);
        if (sameTime(t, current.t)) {
          if (at_break) break;  // shown after the switch below
          emit();
          continue;
        }
        if (t > current.t) break;
        if (hooks.state_output) {
          hermite(previous, current, t, hooks.state_output_indices, values);
          hooks.state_output(t, values);
          continue;
        }
        hermite(previous, current, t, all, values);
        for (int i = 0; i < y_out.size(); ++i) y_out[i] = values[i];
        scratch.setTime(t);
        scratch.updY() = y_out;
        clock.setActiveTime(scratch, clock.activeTime(s));
        if (hooks.sync_scratch) hooks.sync_scratch(s, scratch);
        integrate([&] { system.realize(scratch, hooks.output_stage); });
        out(scratch);
      }
      if (at_break) {
        SimTK::State& advanced = integ->stateAtBreakpoint();
        clock.setActiveTime(advanced, t_break);
        SimTK::Stage changed = SimTK::Stage::Time;
        if (hooks.on_breakpoint)
          changed = std::min(changed, hooks.on_breakpoint(advanced, t_break));
        integrate([&] { integ->restart(changed); });
        if (k <= n_out && sameTime(outputTime(k), t_break)) {
          emit();
          ++k;
        }
        integ->takeEnd(current);
      }
      std::swap(previous, current);
    }
  } catch (const IntegrationFailure& e) {
    stats.failed = true;
    stats.failure =
        "simulation failed at t = " + formatNumber(integ->time()) + " s: " + e.what();
  } catch (const SimulationError& e) {  // an output that cannot be written (not finite)
    stats.failed = true;
    stats.failure =
        "simulation failed at t = " + formatNumber(integ->time()) + " s: " + e.what();
  }
  stats.simulated_time_s = integ->time() - t0;
  stats.steps = integ->steps();
  stats.realizations = integ->realizations();
  stats.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return stats;
}

}  // namespace ehtm
