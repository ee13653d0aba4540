#include "control/delay_line.h"

#include <algorithm>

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
  // Cubic Hermite in l_CE (v_CE is its derivative), and v_CE as the
  // derivative of that cubic: the delayed signals are continuous with a
  // continuous slope, so the integrator sees no kink at every past step.
  const double h = b.t - a.t;
  const double s = (t - a.t) / h, s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
  const double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  const double l = h00 * a.l_CE + h10 * h * a.v_CE + h01 * b.l_CE + h11 * h * b.v_CE;
  const double d00 = (6 * s2 - 6 * s) / h, d10 = 3 * s2 - 4 * s + 1;
  const double d01 = (-6 * s2 + 6 * s) / h, d11 = 3 * s2 - 2 * s;
  const double v = d00 * a.l_CE + d10 * a.v_CE + d01 * b.l_CE + d11 * b.v_CE;
  return {t, l, v};
}

}  // namespace ehtm
