#pragma once
// The minimum-jerk transition (Flash & Hogan 1985) between two postures:
//   x(t) = x0 + (x1 - x0) (10 s^3 - 15 s^4 + 6 s^5),  s = (t - t0) / D in [0, 1],
// with zero velocity and acceleration at both ends and peak velocity
// 1.875 (x1 - x0) / D at the midpoint. A reference trajectory chains such
// steps, each starting at its switch time.

#include <vector>

namespace ehtm {

struct MinimumJerkStep {
  double start_s;     ///< switch time [s]
  double duration_s;  ///< movement duration D [s]
  double from, to;    ///< postures (any unit)
};

double minimumJerk(const MinimumJerkStep& step, double t);
double minimumJerkVelocity(const MinimumJerkStep& step, double t);

/// A chain of steps from `initial`: before the first start, `initial`; each
/// step moves from the previous posture to its own. Steps must not overlap.
class MinimumJerkTrajectory {
 public:
  MinimumJerkTrajectory(double initial, std::vector<MinimumJerkStep> steps);
  double value(double t) const;
  double velocity(double t) const;

 private:
  double initial_;
  std::vector<MinimumJerkStep> steps_;
};

}  // namespace ehtm
