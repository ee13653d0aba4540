#include "experiment/scores.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ehtm {

namespace {

// Linear interpolation at t on the interval [s.t[i - 1], s.t[i]] (0 < i < size).
double interpolate(const Signal& s, std::size_t i, double t) {
  const double w = (t - s.t[i - 1]) / (s.t[i] - s.t[i - 1]);
  return s.value[i - 1] + w * (s.value[i] - s.value[i - 1]);
}

// sampleAt for increasing t: the interval found by walking on from the last
// one (O(1) a sample on a grid), not by bisection.
class Cursor {
 public:
  explicit Cursor(const Signal& s) : s_(s) {
    if (s.t.empty()) throw std::invalid_argument("empty signal");
  }
  double at(double t) {
    if (t <= s_.t.front()) return s_.value.front();
    if (t >= s_.t.back()) return s_.value.back();
    while (s_.t[i_] <= t) ++i_;  // the first time after t, as upper_bound finds
    return interpolate(s_, i_, t);
  }

 private:
  const Signal& s_;
  std::size_t i_{0};
};

}  // namespace

double sampleAt(const Signal& s, double t) {
  if (s.t.empty()) throw std::invalid_argument("empty signal");
  if (t <= s.t.front()) return s.value.front();
  if (t >= s.t.back()) return s.value.back();
  const auto it = std::upper_bound(s.t.begin(), s.t.end(), t);
  return interpolate(s, static_cast<std::size_t>(it - s.t.begin()), t);
}

double meanSquaredError(const Signal& a, const Signal& b, double t0, double t1,
                        double dt) {
  const long n = std::lround((t1 - t0) / dt);
  Cursor at_a(a), at_b(b);
  double sum = 0.0;
  for (long k = 0; k <= n; ++k) {
    const double t = t0 + k * dt;
    const double d = at_a.at(t) - at_b.at(t);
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

CalmMeasures calmMeasures(const Signal& s, double t0, double t_ripple, double tail_s) {
  CalmMeasures m{0, 0, 0, 0, 0};
  const double t_end = s.t.back();
  const double dt = (s.t.back() - s.t.front()) / (s.t.size() - 1);
  const long half = std::max(1L, std::lround(0.010 / dt));  // 20 ms window
  int n_tail = 0;
  double lo = INFINITY, hi = -INFINITY, largest = -INFINITY, rlo = INFINITY,
         rhi = -INFINITY;
  std::vector<double> window_t, residual;
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    if (s.t[i] >= t_end - tail_s) {
      m.plateau += s.value[i];
      ++n_tail;
    }
    if (s.t[i] >= t0) largest = std::max(largest, s.value[i]);
    if (s.t[i] < t_ripple) continue;
    lo = std::min(lo, s.value[i]);
    hi = std::max(hi, s.value[i]);
    const long k = static_cast<long>(i);
    if (k - half < 0 || k + half >= static_cast<long>(s.t.size())) continue;
    double mean = 0;
    for (long j = k - half; j <= k + half; ++j) mean += s.value[j];
    const double r = s.value[i] - mean / (2 * half + 1);
    rlo = std::min(rlo, r);
    rhi = std::max(rhi, r);
    window_t.push_back(s.t[i]);
    residual.push_back(r);
  }
  m.plateau /= n_tail;
  m.overshoot = largest - m.plateau;
  m.ripple_peak_to_peak = hi - lo;
  if (residual.size() < 4) return m;
  m.ringing_peak_to_peak = rhi - rlo;
  if (m.ringing_peak_to_peak == 0.0) return m;
  double best = 0;
  for (double f = 1.0; f < 0.5 / dt; f += 1.0) {
    double re = 0, im = 0;
    for (std::size_t i = 0; i < residual.size(); ++i) {
      re += residual[i] * std::cos(2 * M_PI * f * window_t[i]);
      im += residual[i] * std::sin(2 * M_PI * f * window_t[i]);
    }
    const double amp = re * re + im * im;
    if (amp > best) best = amp, m.dominant_frequency_Hz = f;
  }
  return m;
}

}  // namespace ehtm
