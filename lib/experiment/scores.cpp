#include "experiment/scores.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ehtm {

double sampleAt(const Signal& s, double t) {
  if (s.t.empty()) throw std::invalid_argument("empty signal");
  if (t <= s.t.front()) return s.value.front();
  if (t >= s.t.back()) return s.value.back();
  const auto it = std::upper_bound(s.t.begin(), s.t.end(), t);
  const std::size_t i = static_cast<std::size_t>(it - s.t.begin());
  const double w = (t - s.t[i - 1]) / (s.t[i] - s.t[i - 1]);
  return s.value[i - 1] + w * (s.value[i] - s.value[i - 1]);
}

double meanSquaredError(const Signal& a, const Signal& b, double t0, double t1, double dt) {
  const long n = std::lround((t1 - t0) / dt);
  double sum = 0.0;
  for (long k = 0; k <= n; ++k) {
    const double t = t0 + k * dt;
    const double d = sampleAt(a, t) - sampleAt(b, t);
    sum += d * d;
  }
  return sum / static_cast<double>(n + 1);
}

double peakAbs(const Signal& s, double t0, double t1) {
  double peak = 0.0;
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    if (s.t[i] >= t0 && s.t[i] <= t1) peak = std::max(peak, std::fabs(s.value[i]));
  }
  return peak;
}

double settlingTime(const Signal& s, double target, double band, double t0, double t1) {
  double settled_since = -1.0;
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    if (s.t[i] < t0 || s.t[i] > t1) continue;
    if (std::fabs(s.value[i] - target) <= band) {
      if (settled_since < 0) settled_since = s.t[i];
    } else {
      settled_since = -1.0;
    }
  }
  return settled_since < 0 ? -1.0 : settled_since - t0;
}

}  // namespace ehtm
