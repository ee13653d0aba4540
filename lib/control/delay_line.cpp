#include "control/delay_line.h"

#include <algorithm>
#include <cmath>

#include "common/cubic_hermite.h"
#include "common/quartic_extension.h"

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
  if (samples_.empty()) return {t, 0.0, 0.0, 0.0, 0.0};
  if (t <= samples_.front().t) {
    FibreSample f = samples_.front();
    f.t = t;
    return f;
  }
  if (t >= samples_.back().t) {
    FibreSample b = samples_.back();
    b.t = t;
    return b;
  }
  const auto after =
      std::upper_bound(samples_.begin(), samples_.end(), t,
                       [](double x, const FibreSample& s) { return x < s.t; });
  const FibreSample& b = *after;
  const FibreSample& a = *(after - 1);
  // The integrator's quartic in l_CE where the sample has it, else the cubic
  // Hermite (v_CE is its slope), and v_CE as the slope of either: the delayed
  // signals are continuous with a continuous slope, so the integrator sees no
  // kink at every past step.
  const double h = b.t - a.t, s = (t - a.t) / h;
  const CubicHermite p(h, s);
  double l = 0, v = 0;
  if (std::isfinite(b.l_CE_extension)) {
    const QuarticExtension q(h, a.l_CE, a.v_CE, b.l_CE, b.v_CE, b.l_CE_extension);
    l = q.value(s);
    v = q.slope(s);
  } else {
    l = p.value(a.l_CE, a.v_CE, b.l_CE, b.v_CE);
    v = p.slope(a.l_CE, a.v_CE, b.l_CE, b.v_CE);
  }
  if (std::isfinite(a.dF_SEE_dt) && std::isfinite(b.dF_SEE_dt)) {
    return {t, l, v, p.value(a.F_SEE, a.dF_SEE_dt, b.F_SEE, b.dF_SEE_dt),
            p.slope(a.F_SEE, a.dF_SEE_dt, b.F_SEE, b.dF_SEE_dt)};
  }
  return {t, l, v, a.F_SEE + s * (b.F_SEE - a.F_SEE), (b.F_SEE - a.F_SEE) / h};
}

}  // namespace ehtm
