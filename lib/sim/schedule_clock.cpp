#include "sim/schedule_clock.h"

#include <algorithm>
#include <stdexcept>

#include "sim/value_cast.h"

namespace ehtm {

class ScheduleClock::Impl : public SimTK::Force::Custom::Implementation {
 public:
  explicit Impl(const SimTK::GeneralForceSubsystem& forces) : forces_(forces) {}

  void calcForce(const SimTK::State&, SimTK::Vector_<SimTK::SpatialVec>&,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {}
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

  void realizeTopology(SimTK::State& s) const override {
    std::sort(breakpoints_.begin(), breakpoints_.end());
    breakpoints_.erase(std::unique(breakpoints_.begin(), breakpoints_.end()),
                       breakpoints_.end());
    topology_realized_ = true;
    // Curves feed the velocity-stage muscle inputs; a change re-realizes from Time.
    index_ = forces_.allocateDiscreteVariable(s, SimTK::Stage::Time,
                                              new SimTK::Value<double>(0.0));
  }

  void add(const std::vector<double>& times) {
    if (topology_realized_) {
      throw std::logic_error("ScheduleClock: breakpoints added after realizeTopology");
    }
    breakpoints_.insert(breakpoints_.end(), times.begin(), times.end());
  }

  void limitStep(double max_step_s) {
    max_step_ = max_step_ > 0 ? std::min(max_step_, max_step_s) : max_step_s;
  }
  double maxStep() const { return max_step_; }

  double activeTime(const SimTK::State& s) const {
    return valueOf<double>(forces_.getDiscreteVariable(s, index_));
  }
  void setActiveTime(SimTK::State& s, double t) const {
    SimTK::Value<double>::updDowncast(forces_.updDiscreteVariable(s, index_)).upd() = t;
  }
  double nextBreakpoint(double t, bool include_t) const {
    const auto it = include_t
                        ? std::lower_bound(breakpoints_.begin(), breakpoints_.end(), t)
                        : std::upper_bound(breakpoints_.begin(), breakpoints_.end(), t);
    return it == breakpoints_.end() ? SimTK::Infinity : *it;
  }

 private:
  const SimTK::GeneralForceSubsystem& forces_;
  mutable std::vector<double> breakpoints_;
  mutable bool topology_realized_ = false;
  double max_step_ = 0.0;
  mutable SimTK::DiscreteVariableIndex index_;
};

ScheduleClock::ScheduleClock(SimTK::GeneralForceSubsystem& forces)
    : impl_(new Impl(forces)) {
  SimTK::Force::Custom(forces, impl_);  // the subsystem takes ownership
}

double ScheduleClock::nextBreakpoint(double t, bool include_t) const {
  return impl_->nextBreakpoint(t, include_t);
}

void ScheduleClock::addBreakpoints(const std::vector<double>& times) {
  impl_->add(times);
}

void ScheduleClock::limitStep(double max_step_s) {
  if (!(max_step_s > 0)) throw std::logic_error("ScheduleClock: step limit must be > 0");
  impl_->limitStep(max_step_s);
}

double ScheduleClock::maxStep() const {
  return impl_->maxStep();
}

double ScheduleClock::activeTime(const SimTK::State& s) const {
  return impl_->activeTime(s);
}

void ScheduleClock::setActiveTime(SimTK::State& s, double t) const {
  impl_->setActiveTime(s, t);
}

}  // namespace ehtm
