#pragma once
// Controller tuning (`ehtm tune`): the parameters of a Kistemaker study's
// rows that minimise the MSE against the reference on the source arm, then
// carried to the target arm unchanged, with no optimiser run there (as the
// paper's section 4.4 carries equilibria). The paper left its controller
// parameters "not optimized further beyond the open-loop stimulation level".
//
// Per row, the tuned parameters are those of its type and command:
//   lambda and the hybrids: kp and kd_s per muscle group of the source arm
//     (per_group_gains; else one pair), and with the shift command the lambda
//     shift duration;
//   an intermittent command: also each piece's level g_j and hold_j (alpha
//     has only these).
// The start is the row's own settings (the protocol's gains where it has
// none), the bounds those of the `tuning` block. The objective is one
// simulation of the 3 s protocol and its MSE; it is not smooth (adaptive
// steps, clipping, the settling of a saturating controller), so the search is
// derivative free: NLopt's Subplex by default, which handled this objective
// best of the four measured (docs/commands.md, ehtm tune). A parameter set that
// cannot run (a lambda piece <= 0, a failed simulation) scores a penalty of
// kTuningPenalty_deg2 and the search goes on.
//
// Rows and starts are independent searches, run in parallel on `threads`
// threads; each is sequential and seeded, so the result does not depend on
// the number of threads.

#include <functional>
#include <string>
#include <vector>

#include "experiment/kistemaker_study.h"
#include "experiment/tuning_settings.h"

namespace ehtm {

/// The score of a parameter set that cannot run [deg^2].
constexpr double kTuningPenalty_deg2 = 1e6;

/// One tuned number of a row.
struct TuningParameter {
  enum class Kind { kKp, kKd, kShift, kLevel, kHold };
  Kind kind;
  std::string group;  ///< kp, kd_s: the muscle group (empty: all muscles)
  int piece{-1};      ///< level, hold: the piece j
  std::string
      name;  ///< the row's field, e.g. "kp_by_group.BEF", "intermittent.levels[0]"
  double start, lower, upper;
};

/// The parameters of `row` on `model`, their starts and bounds. InputError
/// naming `context`, the row and the bounds' field if a start lies outside
/// its bounds.
std::vector<TuningParameter> tuningParameters(const ControllerRow& row,
                                              const KistemakerProtocol& p,
                                              const ArmModel& model,
                                              const TuningSettings& s,
                                              const std::string& context);

/// The row with the parameters set to x (per-group gains written for every
/// group, so the row carries to another arm with the same groups).
ControllerRow withParameters(ControllerRow row,
                               const std::vector<TuningParameter>& parameters,
                               const std::vector<double>& x);

/// The tuner's objective: the MSE [deg^2] of one run of `row` on the arm
/// against the reference; kTuningPenalty_deg2 if the row cannot run there.
double tuningObjective(const ArmModel& model, const EquilibriumSet& eps,
                       const ControllerRow& row, const KistemakerProtocol& p,
                       const Signal& reference);

struct MinimiseResult {
  std::vector<double> x;  ///< the best point evaluated
  double value;
  int evaluations;
};

/// The bounded derivative-free search of a function (the tuner's core, on
/// any objective). `batch(evaluations, best)` is called every tenth of the
/// budget.
MinimiseResult minimiseBounded(const std::function<double(const std::vector<double>&)>& f,
                               const std::vector<TuningParameter>& parameters,
                               const std::vector<double>& start, const TuningSettings& s,
                               const std::function<void(int, double)>& batch = {});

struct TuningOptions {
  std::string context{"protocol"};  ///< what error messages call the protocol
  /// The study's options, as the tuning uses them: out_dir holds the
  /// equilibrium cache and, here, tuning.md, tuning.csv and
  /// tuned_protocol.json (the protocol with the tuned rows); empty: nothing
  /// is written or cached. A measured reference (else the reconstructed
  /// one), reoptimise, threads (rows and starts in parallel, and the
  /// equilibria's optimisation) and progress.
  KistemakerStudyOptions study;
};

struct TunedRow {
  ControllerRow before, after;
  std::vector<TuningParameter> parameters;
  std::vector<double> found;
  int evaluations{0};  ///< of every start
  int best_start{0};
  double wall_time_s{0};  ///< of every start, summed over threads
  KistemakerScore source_before, source_after, target_before, target_after;
};

struct TuningResult {
  Signal reference;
  std::vector<TunedRow> rows;
  KistemakerProtocol tuned;  ///< the protocol with the tuned rows
  long evaluations{0};
  double wall_time_s{0};
  std::string markdown;  ///< tuning.md
};

/// Tunes the rows on the source arm and scores them before and after on
/// both arms. InputError for bad settings before any simulation.
TuningResult tuneKistemaker(const KistemakerProtocol& p, const ArmModel& source,
                            const ArmModel& target, const TuningOptions& options);

}  // namespace ehtm
