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
double meanSquaredError(const Signal& a, const Signal& b, double t0, double t1,
                        double dt);

/// The largest |value| in [t0, t1].
double peakAbs(const Signal& s, double t0, double t1);

/// The time, measured from t0, after which |value - target| <= band holds for
/// every sample up to t1; a negative number if it never settles.
double settlingTime(const Signal& s, double target, double band, double t0, double t1);

/// Measures of calm after a ramp (paper Fig. 15): the plateau (mean over the
/// last `tail_s`), the overshoot of the largest value after t0 above it, the
/// peak-to-peak ripple over [t_ripple, end] (which includes a slow approach
/// to the plateau), the ringing: peak to peak of the signal minus its centred
/// 20 ms moving average there (what oscillates faster than 50 Hz or so), and
/// the frequency with the largest discrete-Fourier amplitude of that residual
/// (1 Hz steps up to the Nyquist frequency; 0 if it is flat).
struct CalmMeasures {
  double plateau, overshoot, ripple_peak_to_peak, ringing_peak_to_peak,
      dominant_frequency_Hz;
};
CalmMeasures calmMeasures(const Signal& s, double t0, double t_ripple, double tail_s);

}  // namespace ehtm
