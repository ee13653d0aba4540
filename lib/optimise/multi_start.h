#pragma once
// The machinery both equilibrium searches share (the elbow's angles,
// optimise/equilibrium_search.h; a read model's postures,
// optimise/model_equilibrium.h): NLopt's COBYLA from a fixed start and
// seeded random ones, and the targets run in parallel into one report.

#include <chrono>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <nlopt.hpp>
#include <string>
#include <vector>

#include "optimise/equilibrium_search.h"

namespace ehtm {

/// One start's problem: the objective and the constraints are set on `opt`
/// by `setup`; `judge` gives a point's objective and its largest constraint
/// violation (after the run). Both are called from several threads at once
/// (the starts run in parallel): what they share must be read-only or atomic.
struct MultiStartProblem {
  unsigned variables{0};
  std::function<void(nlopt::opt&)> setup;
  std::function<std::pair<double, double>(const std::vector<double>&)> judge;
  std::string where;          ///< names the target in the progress line
  std::string residual_name;  ///< "|torque|", "largest imbalance"
};

/// COBYLA's evaluations per start. At 3,000, four or five of the elbow's
/// seven starts stopped short of converging and one start alone found the
/// best point at 95 deg, so the last bits of the muscle's forces chose the
/// main job's equilibria; at 10,000 three to five starts reach it
/// (docs/performance.md, "The muscle's powers").
inline constexpr int kEvaluationsPerStart = 10000;

/// The best point whose violation is below kFeasibleResidual, from the
/// fixed start (0.3 each) and options.starts random ones in [0, 1] drawn
/// from `seed` (the first of equals in that order); empty if none is
/// feasible. The starts run on `threads` threads; the result does not
/// depend on their number. Ctrl-C is checked before and after each start.
inline constexpr double kFeasibleResidual = 1e-4;
std::vector<double> multiStart(const MultiStartProblem& problem, unsigned seed,
                               const SearchOptions& options, int threads,
                               std::mutex& print,
                               std::chrono::steady_clock::time_point start);

/// One target's result.
struct TargetResult {
  EquilibriumPoint point;
  long evaluations = 0, failures = 0, simulations = 0;
  bool verified = false;
  std::string error;  ///< no start reached the balance
  std::exception_ptr exception;
};

/// An equilibrium file's header: the model's name and the options' criterion,
/// seed, t1 and gravity (the points are added by searchTargets).
EquilibriumSet equilibriumHeader(const std::string& model, const SearchOptions& options);

/// search(i, seed + i, start_threads, print) for every target i on
/// options.threads threads (the result does not depend on their number),
/// gathered in order into a report on `eps` (its header set by the caller);
/// a target's exception is rethrown here, a target without balance is a
/// SimulationError. Each target runs its starts on start_threads threads:
/// with the targets' own, at most twice options.threads at once, so that
/// the last targets' starts take the cores the finished ones left.
SearchReport searchTargets(
    std::size_t targets, const SearchOptions& options, EquilibriumSet eps,
    const std::function<TargetResult(std::size_t, unsigned, int, std::mutex&)>& search,
    std::chrono::steady_clock::time_point start);

}  // namespace ehtm
