#pragma once
// Cubic Hermite interpolation on one interval [t0, t0 + h] from the values y
// and slopes dy at both ends:
//   p(t) = h00 y0 + h10 h dy0 + h01 y1 + h11 h dy1,   s = (t - t0) / h,
//   h00 = 2s^3 - 3s^2 + 1, h10 = s^3 - 2s^2 + s, h01 = -2s^3 + 3s^2, h11 = s^3 - s^2,
// exact for cubics; its error is at most h^4/384 max|y''''|, and that of its
// slope p'(t) at most sqrt(3)/216 h^3 max|y''''|.

namespace ehtm {

class CubicHermite {
 public:
  /// The weights at t = t0 + s h.
  CubicHermite(double h, double s) : h_(h), s_(s) {
    const double s2 = s * s, s3 = s2 * s;
    h00_ = 2 * s3 - 3 * s2 + 1;
    h10_ = s3 - 2 * s2 + s;
    h01_ = -2 * s3 + 3 * s2;
    h11_ = s3 - s2;
  }
  double value(double y0, double dy0, double y1, double dy1) const {
    return h00_ * y0 + h10_ * h_ * dy0 + h01_ * y1 + h11_ * h_ * dy1;
  }
  double slope(double y0, double dy0, double y1, double dy1) const {
    const double s = s_, s2 = s * s;
    return (6 * s2 - 6 * s) / h_ * y0 + (3 * s2 - 4 * s + 1) * dy0 +
           (-6 * s2 + 6 * s) / h_ * y1 + (3 * s2 - 2 * s) * dy1;
  }

 private:
  double h_, s_, h00_, h10_, h01_, h11_;
};

}  // namespace ehtm
