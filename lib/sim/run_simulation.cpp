#include "sim/run_simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <memory>
#include <stdexcept>
#include <vector>

#include "common/cubic_hermite.h"
#include "common/input_error.h"
#include "ode/rosenbrock_w.h"

namespace ehtm {

namespace {

bool allFinite(const SimTK::Vector& v) {
  for (int i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

// One end of an integrator step.
struct StepEnd {
  double t{};
  SimTK::Vector y, ydot;
  void take(const SimTK::State& s) {
    t = s.getTime();
    y = s.getY();
    ydot = s.getYDot();
  }
};

// Cubic Hermite interpolation of y between two step ends.
void hermite(const StepEnd& a, const StepEnd& b, double t, SimTK::Vector& y) {
  const CubicHermite p(b.t - a.t, (t - a.t) / (b.t - a.t));
  for (int i = 0; i < y.size(); ++i) y[i] = p.value(a.y[i], a.ydot[i], b.y[i], b.ydot[i]);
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
  /// The state after the last step, realized to Acceleration.
  virtual const SimTK::State& state() const = 0;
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

// The Rosenbrock-W method (ode/rosenbrock_w.h) over the system's
// realizations. One State serves the trial stages and holds the accepted
// point between steps: after each accepted step it is set there, realized to
// Acceleration (f for the next step's first stage, and the delay lines'
// samples) and its auto-update discrete variables (the controllers'
// histories) are swapped in, as Simbody's integrators do, so that trial
// stages only ever read the accepted history.
class RosenbrockStepper final : public Stepper, private OdeRightHandSide {
 public:
  RosenbrockStepper(const SimTK::System& system, const IntegratorSettings& settings,
                    std::vector<JacobianGroup> groups,
                    std::vector<JacobianTension> tensions)
      : system_(system),
        settings_(settings),
        groups_(std::move(groups)),
        tensions_(std::move(tensions)),
        base_tension_(tensions_.size()),
        gain_(tensions_.size()) {}

  void initialize(const SimTK::State& s) override {
    state_ = s;
    const int n = state_.getNY();
    RosenbrockWOptions o;
    o.accuracy = settings_.accuracy;
    o.max_step_s = settings_.max_step_s;
    o.fixed_step_s = settings_.fixed_step_s;
    method_ = std::make_unique<RosenbrockW>(n, o);
    y_.resize(n);
    f_.resize(n);
    y_new_.resize(n);
    work_.resize(n);
    perturbed_.resize(n);
    if (groups_.empty()) {  // every column alone, every row
      for (int c = 0; c < n; ++c) groups_.push_back({{c}, {{}}});
    }
    realizeAccepted();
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
    realizeAccepted();
    return true;
  }
  const SimTK::State& state() const override { return state_; }
  SimTK::State& stateAtBreakpoint() override { return state_; }
  void restart(SimTK::Stage) override {
    method_->restart();
    realizeAccepted();
  }
  double time() const override { return t_; }
  long steps() const override { return method_ ? method_->counts().steps : 0; }
  long realizations() const override { return realizations_; }

 private:
  void setY(const Eigen::VectorXd& y) {
    SimTK::Vector& Y = state_.updY();
    for (int i = 0; i < Y.size(); ++i) Y[i] = y[i];
  }
  // Realizes the accepted point and takes its t, y and f.
  void realizeAccepted() {
    ++realizations_;
    at_accepted_ = true;
    system_.realize(state_, SimTK::Stage::Acceleration);
    state_.autoUpdateDiscreteVariables();
    t_ = state_.getTime();
    const SimTK::Vector& Y = state_.getY();
    const SimTK::Vector& Ydot = state_.getYDot();
    for (int i = 0; i < Y.size(); ++i) {
      y_[i] = Y[i];
      f_[i] = Ydot[i];
    }
    if (!y_.allFinite() || !f_.allFinite())
      throw IntegrationFailure("the state is no longer finite");
  }
  // f at a trial point: the state's y and time changed, the rest as accepted.
  bool derivative(double t, const Eigen::VectorXd& y, Eigen::VectorXd& ydot) override {
    at_accepted_ = false;
    state_.setTime(t);
    setY(y);
    ++realizations_;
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
        gain_[i] = tensions_[i].gain(state_);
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
          A(e.row, c) =
              gain_[i] * (e.tension(state_) - base_tension_[i]) / (yp[c] - y[c]);
        }
      }
    }
  }
  static double differenceStep(double y) { return 1e-7 * std::max(1.0, std::fabs(y)); }

  const SimTK::System& system_;
  IntegratorSettings settings_;
  std::vector<JacobianGroup> groups_;
  std::vector<JacobianTension> tensions_;
  std::vector<double> base_tension_, gain_;
  bool at_accepted_{false};
  SimTK::State state_;
  std::unique_ptr<RosenbrockW> method_;
  double t_{};
  Eigen::VectorXd y_, f_, y_new_, work_, perturbed_;
  long realizations_{};
};

std::unique_ptr<Stepper> makeStepper(const SimTK::System& system,
                                     const IntegratorSettings& settings,
                                     const RunHooks& hooks) {
  if (settings.kind == IntegratorKind::kRosenbrockW)
    return std::make_unique<RosenbrockStepper>(system, settings, hooks.jacobian_groups,
                                               hooks.jacobian_tensions);
  return std::make_unique<SimbodyStepper>(system, settings);
}

bool sameTime(double a, double b) {
  return std::fabs(a - b) <= 1e-12 * std::max(1.0, std::fabs(a));
}

}  // namespace

SimulationStats runSimulation(const SimTK::MultibodySystem& system,
                              const SimTK::State& initial, const ScheduleClock& clock,
                              const IntegratorSettings& settings, double end_time_s,
                              double dt_out_s, const OutputCallback& out,
                              const RunHooks& hooks) {
  const auto start = std::chrono::steady_clock::now();
  SimulationStats stats;
  IntegratorSettings limited = settings;
  if (clock.maxStep() > 0) {  // the delay line's contract (ScheduleClock::limitStep)
    limited.max_step_s = settings.max_step_s > 0
                             ? std::min(settings.max_step_s, clock.maxStep())
                             : clock.maxStep();
  }
  const auto integ = makeStepper(system, limited, hooks);
  const double t0 = initial.getTime();
  const long n_out = static_cast<long>(std::ceil((end_time_s - t0) / dt_out_s - 1e-9));
  long k = 1;  // next output index
  const auto outputTime = [&](long i) { return std::min(t0 + i * dt_out_s, end_time_s); };
  // An output of a state the integrator holds (realized already).
  const auto emit = [&](const SimTK::State& s) {
    if (hooks.state_output) {
      hooks.state_output(s.getTime(), s.getY());
    } else {
      out(s);
    }
  };
  try {
    SimTK::State s0 = initial;
    clock.setActiveTime(s0, t0);
    integrate([&] { integ->initialize(s0); });
    emit(integ->state());

    SimTK::State scratch = integ->state();  // the one copy; reused for every output
    StepEnd previous, current;
    previous.take(integ->state());
    SimTK::Vector y_out(previous.y.size());

    while (k <= n_out) {
      const double t_break =
          std::min(clock.nextBreakpoint(integ->time(), false), end_time_s);
      bool stepped = false;
      integrate([&] { stepped = integ->step(t_break); });
      if (!stepped) continue;  // start of an interval: no step taken
      const SimTK::State& s = integ->state();
      current.take(s);
      const bool at_break = sameTime(current.t, t_break) && t_break < end_time_s;
      // Outputs inside the step (and at its end unless a switch happens there).
      for (; k <= n_out; ++k) {
        const double t = outputTime(k);
        if (sameTime(t, current.t)) {
          if (at_break) break;  // shown after the switch below
          emit(s);
          continue;
        }
        if (t > current.t) break;
        hermite(previous, current, t, y_out);
        if (hooks.state_output) {
          hooks.state_output(t, y_out);
          continue;
        }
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
          emit(integ->state());
          ++k;
        }
        current.take(integ->state());
      }
      std::swap(previous, current);
    }
  } catch (const IntegrationFailure& e) {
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
