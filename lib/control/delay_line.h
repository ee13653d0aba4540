#pragma once
// The neural delay line: past samples (t, l_CE, v_CE, F_SEE) of one muscle,
// read at t - delay by cubic Hermite interpolation (v_CE is the slope of l_CE;
// the delayed v_CE is the slope of that cubic), so that the delayed signals
// have no kink at the samples and an error of O(h^4) in l_CE. Where the
// integrator gave its continuous extension of the step (dormand_prince's,
// of order 4), l_CE is that quartic instead and v_CE its slope: an error of
// O(h^5), and a slope of v_CE that jumps at the samples by O(h^3), not
// O(h^2), which a later step across such a point would pay for. The tendon force
// F_SEE (for the Golgi tendon organ) is interpolated the same way with its
// slope dF_SEE/dt where the muscle gives one (the EHTM: the SEE's stiffness
// times its lengthening speed, exact), linearly where it does not (NaN: the
// three-element muscle, whose rigid tendon's force has no cheap slope), an
// error of O(h^2) that stays continuous. It never
// extrapolates: before its first sample it returns the first sample (the
// initial value), and a query later than its last sample returns the last
// one. Samples are added by the simulation on accepted integrator steps only
// (sim/muscle_force.h), so the line holds the trajectory, never a trial
// stage.

#include <cmath>
#include <vector>

namespace ehtm {

struct FibreSample {
  double t;     ///< [s]
  double l_CE;  ///< [m]
  double v_CE;  ///< [m/s]
  /// Tendon force [N]: F_SEE of the EHTM, F_MTU of the three-element muscle
  /// (its tendon is rigid and carries the whole MTU force).
  double F_SEE{0.0};
  double dF_SEE_dt{0.0};  ///< its slope [N/s]; NaN: unknown (linear interpolation)
  /// The integrator's continuous extension of l_CE over the step that ended
  /// at this sample: its term beyond the ends and slopes (r5 of
  /// ode/ode_method.h) [m]; NaN: none (a cubic Hermite instead).
  double l_CE_extension{std::nan("")};
};

class DelayLine {
 public:
  /// Appends a sample; a sample at the time of the last one replaces it.
  void add(const FibreSample& sample);
  /// Drops samples no longer needed for queries at or after t_oldest_query,
  /// keeping the one at or before it.
  void dropBefore(double t_oldest_query);
  /// The interpolated sample at t (see the header comment).
  FibreSample at(double t) const;
  bool empty() const { return samples_.empty(); }
  std::size_t size() const { return samples_.size(); }
  const std::vector<FibreSample>& samples() const { return samples_; }

 private:
  std::vector<FibreSample> samples_;
};

}  // namespace ehtm
