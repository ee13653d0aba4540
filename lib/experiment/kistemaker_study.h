#pragma once
// The Kistemaker et al. (2006) study end to end: the source arm's
// equilibria (cached, keyed on what made them), their transfer to the target
// arm, every row on both arms and their scores. The protocol and its rows:
// experiment/kistemaker_protocol.h; one run and its score:
// experiment/kistemaker_run.h; the tables: experiment/kistemaker_report.h.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "experiment/kistemaker_protocol.h"
#include "experiment/kistemaker_run.h"

namespace ehtm {

// The whole study ------------------------------------------------------------

struct KistemakerStudyOptions {
  /// Output folder: equilibrium files (a cache: reused unless reoptimise),
  /// reference.csv, each run's time series as it finishes, table.md,
  /// table.csv and report.html. Empty: nothing is written and nothing is cached.
  std::string out_dir;
  /// A measured reference (replaces the reconstruction), and what to call it.
  std::optional<Signal> reference;
  std::string reference_name;
  bool reoptimise{false};
  /// Also write report.html (experiment/kistemaker_page.h) into out_dir.
  bool report{true};
  int threads{2};  ///< for the optimisation
  /// Progress lines (empty: none).
  std::function<void(const std::string&)> progress;
};

struct KistemakerControllerResult {
  ControllerRow controller;
  KistemakerRun run;
  TimeSeries series;  ///< t, angle_deg, omega_deg_s, reference_deg, per muscle stim, q,
                      ///< l_CE, F_MTU
  KistemakerScore score;
  double paper_mse_deg2;  ///< NaN: the paper gives none
};

struct KistemakerArmResult {
  std::string label;
  EquilibriumSet eps;
  std::vector<KistemakerControllerResult> runs;
};

struct KistemakerStudyResult {
  Signal reference;
  /// The reference's peak angular velocity per step [deg/s] (finite differences).
  std::vector<double> reference_peak_velocity_deg_s;
  std::vector<KistemakerArmResult> arms;  ///< source, then target
  /// The transfer's angle error per iteration and equilibrium [deg] (empty if
  /// the cached equilibria were used).
  std::vector<std::vector<double>> transfer_error_deg;
  std::string markdown;  ///< table.md
};

/// The study's first stage: the source arm's equilibria, from the cache in
/// out_dir unless reoptimise (or unfit), else optimised as the protocol says
/// and verified (SimulationError if one does not hold); written to the cache.
EquilibriumSet kistemakerSourceEquilibria(const KistemakerProtocol& p,
                                          const ArmModel& source,
                                          const KistemakerStudyOptions& options,
                                          bool* fresh = nullptr);

struct KistemakerEquilibria {
  EquilibriumSet source, target;
  /// The transfer's angle error per iteration and equilibrium [deg] (empty if
  /// the cached ones were used).
  std::vector<std::vector<double>> transfer_error_deg;
};

/// The study's first two stages: the source arm's equilibria
/// (kistemakerSourceEquilibria) and their transfer to the target arm, cached
/// in out_dir together.
KistemakerEquilibria kistemakerEquilibria(const KistemakerProtocol& p,
                                          const ArmModel& source, const ArmModel& target,
                                          const KistemakerStudyOptions& options);

/// Optimises (or reuses) the source arm's equilibria, transfers them to the
/// target arm, runs every controller on both, scores them. InputError for bad
/// input; SimulationError when a run fails (its rows are written first).
KistemakerStudyResult runKistemakerStudy(const KistemakerProtocol& p,
                                         const ArmModel& source, const ArmModel& target,
                                         const KistemakerStudyOptions& options);

}  // namespace ehtm
