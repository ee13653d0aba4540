#include "control/delay_line.h"

#include <algorithm>

#include "common/cubic_hermite.h"

namespace ehtm {

void DelayLine::add(const FibreSample& sample) {
  if (!samples_.empty() && samples_.back().t == sample.t) {
    samples_.back() = sample;
  } else {
    samples_.push_back(sample);
  }
}

void DelayLine::dropBefore(double t_oldest_query) {
  // Keep the last sample at or before the oldest query time.
  std::size_t first_needed = 0;
  while (first_needed + 1 < samples_.size() &&
         samples_[first_needed + 1].t <= t_oldest_query) {
    ++first_needed;
  }
  samples_.erase(samples_.begin(), samples_.begin() + static_cast<long>(first_needed));
}

FibreSample DelayLine::at(double t) const {
  if (samples_.empty()) return {t, 0.0, 0.0};
  if (t <= samples_.front().t) return {t, samples_.front().l_CE, samples_.front().v_CE};
  if (t >= samples_.back().t) return {t, samples_.back().l_CE, samples_.back().v_CE};
  const auto after =
      std::upper_bound(samples_.begin(), samples_.end(), t,
                       [](double x, const FibreSample& s) { return x < s.t; });
  const FibreSample& b = *after;
  const FibreSample& a = *(after - 1);
  // Cubic Hermite in l_CE (v_CE is its slope), and v_CE as the slope of that
  // cubic: the delayed signals are continuous with a continuous slope, so the
  // integrator sees no kink at every past step.
  const CubicHermite p(b.t - a.t, (t - a.t) / (b.t - a.t));
  const double l = p.value(a.l_CE, a.v_CE, b.l_CE, b.v_CE);
  const double v = p.slope(a.l_CE, a.v_CE, b.l_CE, b.v_CE);
  return {t, l, v};
}

}  // namespace ehtm
