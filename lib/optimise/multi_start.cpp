#include "optimise/multi_start.h"

#include <cstdio>
#include <limits>
#include <random>

#include "common/interrupt.h"
#include "common/parallel_for.h"
#include "common/simulation_error.h"

namespace ehtm {

std::vector<double> multiStart(const MultiStartProblem& problem, unsigned seed,
                               const SearchOptions& options, std::mutex& print,
                               std::chrono::steady_clock::time_point start) {
  const unsigned n = problem.variables;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> best_x;
  for (int k = 0; k <= options.starts; ++k) {
    std::vector<double> x(n, 0.3);
    if (k > 0)
      for (double& v : x) v = unit(rng);
    nlopt::opt opt(nlopt::LN_COBYLA, n);
    opt.set_lower_bounds(std::vector<double>(n, 0.0));
    opt.set_upper_bounds(std::vector<double>(n, 1.0));
    problem.setup(opt);
    opt.set_xtol_rel(1e-7);
    opt.set_maxeval(kEvaluationsPerStart);
    double value = 0;
    try {
      opt.optimize(x, value);
    } catch (const std::exception&) {
      // COBYLA ends with roundoff or a limit: x holds its last point; judged below.
    }
    checkInterrupt();  // between starts: NLopt would swallow it inside
    const auto [v, residual] = problem.judge(x);
    if (residual < kFeasibleResidual && v < best) {
      best = v;
      best_x = x;
    }
    if (!options.quiet) {
      std::lock_guard<std::mutex> lock(print);
      std::fprintf(stderr,
                   "  %s start %d/%d: objective %.6g, %s %.2e, best %.6g, %ld "
                   "evaluations, %.2f s\n",
                   problem.where.c_str(), k + 1, options.starts + 1, v,
                   problem.residual_name.c_str(), residual, best, problem.evaluations(),
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
                       .count());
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
    const std::function<TargetResult(std::size_t, unsigned, std::mutex&)>& search,
    std::chrono::steady_clock::time_point start) {
  std::vector<TargetResult> results(targets);
  std::mutex print;
  parallelFor(targets, options.threads, [&](std::size_t i) {
    try {
      results[i] = search(i, options.seed + static_cast<unsigned>(i), print);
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
