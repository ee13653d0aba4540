#include "experiment/minimum_jerk.h"

#include <algorithm>
#include <stdexcept>

namespace ehtm {

double minimumJerk(const MinimumJerkStep& step, double t) {
  const double s = std::clamp((t - step.start_s) / step.duration_s, 0.0, 1.0);
  return step.from + (step.to - step.from) * s * s * s * (10 - 15 * s + 6 * s * s);
}

double minimumJerkVelocity(const MinimumJerkStep& step, double t) {
  const double s = (t - step.start_s) / step.duration_s;
  if (s <= 0 || s >= 1) return 0.0;
  return (step.to - step.from) / step.duration_s * 30 * s * s * (1 - s) * (1 - s);
}

MinimumJerkTrajectory::MinimumJerkTrajectory(double initial,
                                             std::vector<MinimumJerkStep> steps)
    : initial_(initial), steps_(std::move(steps)) {
  for (std::size_t i = 1; i < steps_.size(); ++i) {
    if (steps_[i].start_s < steps_[i - 1].start_s + steps_[i - 1].duration_s) {
      throw std::invalid_argument("minimum-jerk steps overlap");
    }
  }
}

double MinimumJerkTrajectory::value(double t) const {
  double x = initial_;
  for (const MinimumJerkStep& s : steps_) {
    if (t >= s.start_s) x = minimumJerk(s, t);
  }
  return x;
}

double MinimumJerkTrajectory::velocity(double t) const {
  double v = 0.0;
  for (const MinimumJerkStep& s : steps_) v += minimumJerkVelocity(s, t);
  return v;
}

}  // namespace ehtm
