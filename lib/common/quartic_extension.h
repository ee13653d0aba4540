#pragma once
// A one-step method's continuous extension of order 4 on one step
// [t0, t0 + h] (dormand_prince's, Shampine 1986): from the values y and
// slopes dy at both ends and one term r5 of the method's stages,
//   p(t) = y0 + s (d + (1 - s) (c + s (e + (1 - s) r5))),   s = (t - t0) / h,
//   d = y1 - y0, c = h dy0 - d, e = d - h dy1 - c,
// which meets both ends' values and slopes; with r5 = 0 it is the cubic
// Hermite through them (common/cubic_hermite.h).

namespace ehtm {

class QuarticExtension {
 public:
  QuarticExtension(double h, double y0, double dy0, double y1, double dy1, double r5)
      : h_(h), y0_(y0), d_(y1 - y0), c_(h * dy0 - d_), e_(d_ - h * dy1 - c_), r5_(r5) {}
  double value(double s) const { return y0_ + s * (d_ + (1 - s) * middle(s)); }
  /// dp/dt.
  double slope(double s) const {
    const double inner = e_ + (1 - s) * r5_;  // middle(s) = c + s inner
    const double middle_slope = inner - s * r5_;
    return (d_ + (1 - s) * middle(s) + s * ((1 - s) * middle_slope - middle(s))) / h_;
  }

 private:
  double middle(double s) const { return c_ + s * (e_ + (1 - s) * r5_); }
  double h_, y0_, d_, c_, e_, r5_;
};

}  // namespace ehtm
