#include "optimise/multi_start.h"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <random>

#include "common/interrupt.h"
#include "common/parallel_for.h"
#include "common/simulation_error.h"

namespace ehtm {

std::vector<double> multiStart(const MultiStartProblem& problem, unsigned seed,
                               const SearchOptions& options, int threads,
                               std::mutex& print,
                               std::chrono::steady_clock::time_point start) {
  const unsigned n = problem.variables;
  // Every start's point first, in the order the seed gives them, so that the
  // starts can run on any thread.
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<std::vector<double>> x(static_cast<std::size_t>(options.starts) + 1,
                                     std::vector<double>(n, 0.3));
  for (std::size_t k = 1; k < x.size(); ++k)
    for (double& v : x[k]) v = unit(rng);
  std::vector<std::pair<double, double>> judged(x.size());
  parallelFor(x.size(), threads, [&](std::size_t k) {
    checkInterrupt();  // no start begins after Ctrl-C
    nlopt::opt opt(nlopt::LN_COBYLA, n);
    opt.set_lower_bounds(std::vector<double>(n, 0.0));
    opt.set_upper_bounds(std::vector<double>(n, 1.0));
    problem.setup(opt);
    opt.set_xtol_rel(1e-7);
    opt.set_maxeval(kEvaluationsPerStart);
    double value = 0;
    try {
      opt.optimize(x[k], value);
    } catch (const std::exception&) {
      // COBYLA ends with roundoff or a limit: x holds its last point; judged below.
    }
    checkInterrupt();  // NLopt would swallow it inside
    judged[k] = problem.judge(x[k]);
    if (!options.quiet) {
      std::lock_guard<std::mutex> lock(print);
      std::fprintf(stderr, "  %s start %zu/%zu: objective %.6g, %s %.2e, %.2f s\n",
                   problem.where.c_str(), k + 1, x.size(), judged[k].first,
                   problem.residual_name.c_str(), judged[k].second,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
                       .count());
    }
  });
  // The best feasible point, the first of equals in the starts' order.
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> best_x;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const auto [v, residual] = judged[k];
    if (residual < kFeasibleResidual && v < best) {
      best = v;
      best_x = x[k];
    }
  }
  return best_x;
}

EquilibriumSet equilibriumHeader(const std::string& model, const SearchOptions& options) {
  EquilibriumSet eps;
  eps.model = model;
  eps.criterion = criterionName(options.criterion);
  eps.seed = options.seed;
  eps.t1_s = options.t1_s;
  eps.gravity = options.gravity;
  return eps;
}

SearchReport searchTargets(
    std::size_t targets, const SearchOptions& options, EquilibriumSet eps,
    const std::function<TargetResult(std::size_t, unsigned, int, std::mutex&)>& search,
    std::chrono::steady_clock::time_point start) {
  std::vector<TargetResult> results(targets);
  std::mutex print;
  const int running =
      std::max(1, static_cast<int>(std::min<std::size_t>(
                      static_cast<std::size_t>(options.threads), targets)));
  const int start_threads = static_cast<int>(
      std::clamp<long long>(2LL * options.threads / running, 1, options.threads));
  parallelFor(targets, options.threads, [&](std::size_t i) {
    try {
      results[i] =
          search(i, options.seed + static_cast<unsigned>(i), start_threads, print);
    } catch (...) {  // rethrown below in the targets' order, beside their errors
      results[i].exception = std::current_exception();
    }
  });

  SearchReport report;
  report.eps = std::move(eps);
  for (TargetResult& r : results) {
    if (r.exception) std::rethrow_exception(r.exception);
    if (!r.error.empty()) throw SimulationError(r.error);
    report.evaluations += r.evaluations;
    report.failures += r.failures;
    report.simulations += r.simulations;
    report.all_verified = report.all_verified && r.verified;
    report.eps.equilibria.push_back(r.point);
  }
  report.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace ehtm
