#pragma once
// Scores of a simulated trajectory against a reference (paper section 3.2):
// mean squared error on a common time grid, peak angular speed within a
// window, and settling time into a band (entered and never left again within
// the window). Pure functions on sampled signals.

#include <vector>

namespace ehtm {

struct Signal {
  std::vector<double> t;      ///< [s], increasing
  std::vector<double> value;  ///< same length
};

/// Linear interpolation of a signal at t (held constant outside its range).
double sampleAt(const Signal& s, double t);

/// Mean of (a - b)^2 over the grid t0, t0 + dt, ..., t1 (both interpolated).
double meanSquaredError(const Signal& a, const Signal& b, double t0, double t1, double dt);

/// The largest |value| in [t0, t1].
double peakAbs(const Signal& s, double t0, double t1);

/// The time, measured from t0, after which |value - target| <= band holds for
/// every sample up to t1; a negative number if it never settles.
double settlingTime(const Signal& s, double target, double band, double t0, double t1);

}  // namespace ehtm
