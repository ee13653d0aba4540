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
  const double w = (t - a.t) / (b.t - a.t);
  return {t, a.l_CE + w * (b.l_CE - a.l_CE), a.v_CE + w * (b.v_CE - a.v_CE)};
}

}  // namespace ehtm
