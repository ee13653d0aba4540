#pragma once
// What the benchmark programs share (ehtm_bench, ehtm_bench_mujoco): medians
// of repeated runs, a timed Kistemaker run, and the female arm's equilibria.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "experiment/kistemaker_study.h"
#include "experiment/scores.h"

namespace ehtm::bench {

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// The largest |a - ref| [the signals' unit] over ref's samples (a read at
/// ref's times), and ref's time where it is [s]: the accuracy benchmarks'
/// measure of a run against a tight reference run.
struct LargestDifference {
  double value{0.0};
  double t_s{0.0};
};
inline LargestDifference largestDifference(const Signal& a, const Signal& ref) {
  LargestDifference d;
  for (std::size_t i = 0; i < ref.t.size(); ++i) {
    const double e = std::fabs(sampleAt(a, ref.t[i]) - ref.value[i]);
    if (e > d.value) d = {e, ref.t[i]};
  }
  return d;
}

/// The protocol's run of one controller type, `reps` times; `*wall` is the
/// median wall time of the simulations [s]; returns the last run.
inline KistemakerRun timedKistemaker(const ArmModel& model, const EquilibriumSet& eps,
                                     ControllerType type, const KistemakerProtocol& p,
                                     double* wall, int reps) {
  std::vector<double> w;
  KistemakerRun run;
  for (int r = 0; r < reps; ++r) {
    run = runKistemaker(model, eps, type, p, {});
    w.push_back(run.stats.wall_time_s);
  }
  *wall = median(w);
  return run;
}

/// The study's own first stage (optimised and verified) or, if a path is
/// given, that equilibrium file.
inline EquilibriumSet benchEquilibria(const KistemakerProtocol& p, const ArmModel& model,
                                      const std::string& eps_path) {
  return eps_path.empty() ? kistemakerSourceEquilibria(p, model, KistemakerStudyOptions{})
                          : readEpsFile(eps_path, model);
}

}  // namespace ehtm::bench
