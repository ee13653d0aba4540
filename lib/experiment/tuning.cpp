#include "experiment/tuning.h"

#include "common/interrupt.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <nlohmann/json.hpp>
#include <nlopt.hpp>
#include <random>

#include "common/format_cell.h"
#include "common/input_error.h"
#include "common/output_file.h"
#include "common/parallel_for.h"
#include "common/simulation_error.h"

namespace ehtm {

namespace {}  // namespace

std::vector<TuningParameter> tuningParameters(const ControllerRow& row,
                                              const KistemakerProtocol& p,
                                              const ArmModel& model,
                                              const TuningSettings& s,
                                              const std::string& context) {
  using K = TuningParameter::Kind;
  std::vector<TuningParameter> out;
  const std::string rctx = context + ": row '" + row.label() + "'";
  const auto add = [&](K kind, std::string group, int piece, std::string name,
                       double start, const std::vector<double>& bounds,
                       const char* bounds_field, double upper_cap = INFINITY) {
    const double upper = std::min(bounds[1], upper_cap);
    if (!(start >= bounds[0] && start <= upper)) {
      throw InputError(rctx + ": the start " + name + " = " + formatNumber(start) +
                       " lies outside field 'tuning." + bounds_field + "' = [" +
                       formatNumber(bounds[0]) + ", " + formatNumber(upper) + "]");
    }
    out.push_back(
        {kind, std::move(group), piece, std::move(name), start, bounds[0], upper});
  };
  if (row.type != ControllerType::kAlpha) {
    if (s.per_group_gains) {
      for (const std::string& g : model.groups()) {
        add(K::kKp, g, -1, "kp_by_group." + g, rowKp(row, p, g), s.kp_bounds,
            "kp_bounds");
      }
      for (const std::string& g : model.groups()) {
        add(K::kKd, g, -1, "kd_s_by_group." + g, rowKd(row, p, g), s.kd_s_bounds,
            "kd_s_bounds");
      }
    } else {
      if (!row.kp_by_group.empty() || !row.kd_s_by_group.empty()) {
        throw InputError(rctx +
                         ": has gains per group; tune it with "
                         "'tuning.per_group_gains' true");
      }
      // No per-group values (checked above): the row's own gains, or the protocol's.
      add(K::kKp, "", -1, "kp", rowKp(row, p, ""), s.kp_bounds, "kp_bounds");
      add(K::kKd, "", -1, "kd_s", rowKd(row, p, ""), s.kd_s_bounds, "kd_s_bounds");
    }
    if (row.command == CommandForm::kShift) {
      add(K::kShift, "", -1, "lambda_shift_duration_s", rowShift(row, p),
          s.shift_bounds_s, "shift_bounds_s", shortestStep(p));
    }
  }
  if (row.command == CommandForm::kIntermittent) {
    const IntermittentCommand& c = row.intermittent;
    const double hold_cap =
        0.999 * shortestStep(p) / static_cast<double>(c.levels.size());
    for (std::size_t j = 0; j < c.levels.size(); ++j) {
      const std::string piece = "[" + std::to_string(j) + "]";
      add(K::kLevel, "", static_cast<int>(j), "intermittent.levels" + piece, c.levels[j],
          s.level_bounds, "level_bounds");
      add(K::kHold, "", static_cast<int>(j), "intermittent.hold_s" + piece, c.hold_s[j],
          s.hold_bounds_s, "hold_bounds_s", hold_cap);
    }
  }
  return out;
}

ControllerRow withParameters(ControllerRow row,
                             const std::vector<TuningParameter>& parameters,
                             const std::vector<double>& x) {
  using K = TuningParameter::Kind;
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const TuningParameter& q = parameters[i];
    switch (q.kind) {
      case K::kKp:
        (q.group.empty() ? row.kp : row.kp_by_group[q.group]) = x[i];
        break;
      case K::kKd:
        (q.group.empty() ? row.kd_s : row.kd_s_by_group[q.group]) = x[i];
        break;
      case K::kShift:
        row.lambda_shift_duration_s = x[i];
        break;
      case K::kLevel:
        row.intermittent.levels[static_cast<std::size_t>(q.piece)] = x[i];
        break;
      case K::kHold:
        row.intermittent.hold_s[static_cast<std::size_t>(q.piece)] = x[i];
        break;
    }
  }
  return row;
}

namespace {

nlopt::algorithm nloptAlgorithm(TuningAlgorithm a) {
  switch (a) {
    case TuningAlgorithm::kNelderMead:
      return nlopt::LN_NELDERMEAD;
    case TuningAlgorithm::kBobyqa:
      return nlopt::LN_BOBYQA;
    case TuningAlgorithm::kCobyla:
      return nlopt::LN_COBYLA;
    case TuningAlgorithm::kSubplex:
      break;
  }
  return nlopt::LN_SBPLX;
}

struct Search {
  const std::function<double(const std::vector<double>&)>* f;
  const std::function<void(int, double)>* batch;
  int every;
  int evaluations{0};
  double best{INFINITY};
  std::vector<double> best_x;
};

double trampoline(unsigned n, const double* x, double*, void* data) {
  auto* s = static_cast<Search*>(data);
  const std::vector<double> point(x, x + n);
  const double v = (*s->f)(point);
  ++s->evaluations;
  // The first of equal values wins: the result does not depend on timing.
  if (v < s->best || s->best_x.empty()) {
    s->best = v;
    s->best_x = point;
  }
  if (*s->batch && s->evaluations % s->every == 0) (*s->batch)(s->evaluations, s->best);
  return v;
}

}  // namespace

MinimiseResult minimiseBounded(const std::function<double(const std::vector<double>&)>& f,
                               const std::vector<TuningParameter>& parameters,
                               const std::vector<double>& start, const TuningSettings& s,
                               const std::function<void(int, double)>& batch) {
  const unsigned n = static_cast<unsigned>(parameters.size());
  if (n == 0) return {{}, f({}), 1};
  Search search{&f, &batch, std::max(1, s.max_evaluations / 10), 0, INFINITY, {}};
  std::vector<double> lower, upper, step;
  for (const TuningParameter& q : parameters) {
    lower.push_back(q.lower);
    upper.push_back(q.upper);
    step.push_back(q.upper > q.lower ? 0.1 * (q.upper - q.lower) : 1e-6);
  }
  // BOBYQA needs at least two dimensions; a one-parameter row uses Subplex.
  const nlopt::algorithm algorithm = n < 2 && s.algorithm == TuningAlgorithm::kBobyqa
                                         ? nlopt::LN_SBPLX
                                         : nloptAlgorithm(s.algorithm);
  nlopt::opt opt(algorithm, n);
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_initial_step(step);
  opt.set_min_objective(trampoline, &search);
  opt.set_maxeval(s.max_evaluations);
  opt.set_xtol_rel(s.xtol_rel);
  std::vector<double> x = start;
  double value = 0;
  try {
    opt.optimize(x, value);
  } catch (const nlopt::roundoff_limited&) {
    // The best point so far stands.
  } catch (const std::exception&) {
    checkInterrupt();  // NLopt turns an exception of the objective into its own
    throw;
  }
  return {search.best_x, search.best, search.evaluations};
}

namespace {

// The protocol's reference on the score grid, and what to call it.
Signal tuningReference(const KistemakerProtocol& p, const TuningOptions& o) {
  return o.study.reference ? *o.study.reference : referenceSignal(p);
}

}  // namespace

double tuningObjective(const ArmModel& model, const EquilibriumSet& eps,
                       const ControllerRow& row, const KistemakerProtocol& p,
                       const Signal& reference) {
  try {
    const KistemakerRun run = runKistemaker(model, eps, row, p, {});
    if (run.stats.failed) return kTuningPenalty_deg2;
    const double mse = scoreRun(run, reference, p).mse_deg2;
    return std::isfinite(mse) ? mse : kTuningPenalty_deg2;
  } catch (const InputError&) {  // a lambda piece <= 0: this point cannot run
    return kTuningPenalty_deg2;
  }
}

namespace {

KistemakerScore score(const ArmModel& model, const EquilibriumSet& eps,
                      const ControllerRow& row, const KistemakerProtocol& p,
                      const Signal& reference) {
  const KistemakerRun run = runKistemaker(model, eps, row, p, {});
  if (run.stats.failed) {
    throw SimulationError(model.name + " " + row.label() + ": " + run.stats.failure,
                          run.stats.simulated_time_s);
  }
  return scoreRun(run, reference, p);
}

std::vector<std::size_t> rowsToTune(const KistemakerProtocol& p, const std::string& ctx) {
  std::vector<std::size_t> rows;
  const auto tunable = [](const ControllerRow& r) {
    return r.type != ControllerType::kAlpha || r.command == CommandForm::kIntermittent;
  };
  if (p.tuning.rows.empty()) {
    for (std::size_t i = 0; i < p.controllers.size(); ++i)
      if (tunable(p.controllers[i])) rows.push_back(i);
  }
  for (const std::string& name : p.tuning.rows) {
    const ControllerRow* it = findRow(p, name);
    if (it == nullptr) {
      throw InputError(ctx + ": field 'tuning.rows' names '" + name +
                       "', which is not a row of 'controllers'");
    }
    if (!tunable(*it)) {
      throw InputError(ctx + ": field 'tuning.rows' names '" + name +
                       "', which has nothing to tune (alpha with the shift command)");
    }
    rows.push_back(static_cast<std::size_t>(it - p.controllers.data()));
  }
  if (rows.empty()) throw InputError(ctx + ": no row of 'controllers' has a parameter");
  return rows;
}

// "before -> after" of each score column (scoreColumns), "never" for a step
// that did not settle.
std::string scoreCells(const KistemakerScore& before, const KistemakerScore& after,
                       std::size_t steps) {
  const std::vector<ScoreColumn> b = scoreColumns(before, steps),
                                 a = scoreColumns(after, steps);
  std::string md;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const auto cell = [&](const ScoreColumn& c) {
      switch (c.kind) {
        case ScoreColumn::Kind::kMse:
          return formatCell(c.value, "%.2f");
        case ScoreColumn::Kind::kPeakVelocity:
          return formatCell(c.value, "%.0f");
        case ScoreColumn::Kind::kSettlingTime:
          return std::isnan(c.value) ? std::string("never") : formatCell(c.value, "%.3f");
      }
      return std::string();
    };
    md += " | " + cell(b[i]) + " -> " + cell(a[i]);
  }
  return md + " |\n";
}

std::string tuningMarkdown(const TuningResult& r, const KistemakerProtocol& p,
                           const TuningOptions& o, int threads) {
  const TuningSettings& s = p.tuning;
  std::string md =
      "# Controller tuning: Kistemaker et al. (2006) fast elbow movements\n\n"
      "Tuned on " +
      p.source_arm.label + " against " +
      (o.study.reference ? "the reference " + o.study.reference_name
                         : std::string("the reconstructed minimum-jerk reference")) +
      "; the tuned rows are carried to " + p.target_arm.label +
      " unchanged (gains by muscle group, intermittent levels scaled by its own "
      "equilibria), with no optimiser run there. NLopt " +
      tuningAlgorithmNames().name(s.algorithm) + ", at most " +
      std::to_string(s.max_evaluations) + " simulations per row and start, " +
      std::to_string(s.starts) + " start(s) per row (seed " + std::to_string(s.seed) +
      "), gains " +
      (s.per_group_gains ? "per muscle group" : "one pair for all muscles") +
      "; neural delay " + formatCell(p.delay_s, "%g") + " s. " +
      std::to_string(r.evaluations) + " simulations in " +
      formatCell(r.wall_time_s, "%.1f") + " s wall on " + std::to_string(threads) +
      " thread(s).\n\n| row | arm";
  const std::size_t steps = p.switch_times_s.size();
  std::string rule = "|---|---";
  for (const ScoreColumn& c : scoreColumns(KistemakerScore{}, steps)) {
    md += " | " + c.title;
    rule += "|---";
  }
  md += " |\n" + rule + "|\n";
  for (const TunedRow& row : r.rows) {
    md += "| " + row.before.label() + " | " + p.source_arm.label + " (tuned)" +
          scoreCells(row.source_before, row.source_after, steps);
    md += "| " + row.before.label() + " | " + p.target_arm.label + " (transferred)" +
          scoreCells(row.target_before, row.target_after, steps);
  }
  md += "\nBefore -> after. Settling: into a " + formatCell(p.settling_band_deg, "%g") +
        " deg band around the target, held until the next switch.\n";
  for (const TunedRow& row : r.rows) {
    md += "\n## " + row.before.label() + "\n\n" + std::to_string(row.evaluations) +
          " simulations, " + formatCell(row.wall_time_s, "%.1f") +
          " s; best from start " + std::to_string(row.best_start + 1) +
          ".\n\n"
          "| parameter | start | found | bounds |\n|---|---|---|---|\n";
    for (std::size_t i = 0; i < row.parameters.size(); ++i) {
      const TuningParameter& q = row.parameters[i];
      md += "| " + q.name + " | " + formatCell(q.start, "%.4g") + " | " +
            formatCell(row.found[i], "%.4g") + " | [" + formatCell(q.lower, "%.4g") +
            ", " + formatCell(q.upper, "%.4g") + "] |\n";
    }
  }
  return md;
}

std::string tuningCsv(const TuningResult& r, const KistemakerProtocol& p) {
  const std::size_t steps = p.switch_times_s.size();
  std::string csv = "row,arm,stage";
  for (const std::string& name : scoreColumnNames(steps)) csv += "," + name;
  csv += "\n";
  const auto line = [&](const std::string& row, const std::string& arm, const char* stage,
                        const KistemakerScore& s) {
    csv += row + "," + arm + "," + stage;
    for (const ScoreColumn& c : scoreColumns(s, steps)) {
      const bool mse = c.kind == ScoreColumn::Kind::kMse;
      csv += "," + (!mse && std::isnan(c.value)
                        ? std::string()
                        : formatCell(c.value, c.kind == ScoreColumn::Kind::kPeakVelocity
                                                  ? "%.2f"
                                                  : "%.4f"));
    }
    csv += "\n";
  };
  for (const TunedRow& row : r.rows) {
    const std::string name = row.before.label();
    line(name, p.source_arm.label, "before", row.source_before);
    line(name, p.source_arm.label, "after", row.source_after);
    line(name, p.target_arm.label, "before", row.target_before);
    line(name, p.target_arm.label, "after", row.target_after);
  }
  return csv;
}

}  // namespace

TuningResult tuneKistemaker(const KistemakerProtocol& p, const ArmModel& source,
                            const ArmModel& target, const TuningOptions& o) {
  const auto start_time = std::chrono::steady_clock::now();
  const std::string& ctx = o.context;
  validate(p.tuning, ctx + ": tuning");
  if (!(o.study.threads >= 1))
    throw outOfRange("tuning", "threads", o.study.threads, "[1, inf)");
  const std::vector<std::size_t> rows = rowsToTune(p, ctx);
  // Every start and bound is checked, and every row fits both arms, before
  // any simulation.
  if (p.tuning.per_group_gains) {  // the tuned gains must carry to the target by group
    for (const std::string& g : source.groups()) {
      if (target.groupMembers(g).empty()) {
        throw InputError(ctx +
                         ": field 'tuning.per_group_gains' is true, but the group " + g +
                         " of " + source.name + " is not a group of " + target.name +
                         " (the tuned gains could not be carried there)");
      }
    }
  }
  std::vector<std::vector<TuningParameter>> parameters;
  for (std::size_t i : rows) {
    validateRow(p.controllers[i], p, &target, ctx);
    parameters.push_back(tuningParameters(p.controllers[i], p, source, p.tuning, ctx));
  }
  std::mutex progress_mutex;
  const auto progress = [&](const std::string& line) {
    if (!o.study.progress) return;
    const std::lock_guard<std::mutex> lock(progress_mutex);
    o.study.progress(line);
  };

  const KistemakerEquilibria eq = kistemakerEquilibria(p, source, target, o.study);
  TuningResult result;
  result.reference = tuningReference(p, o);

  // The tasks: every row and start, each a sequential seeded search.
  struct Task {
    std::size_t row;  // index into `rows`
    int start;
    MinimiseResult found;
    double wall_time_s;
  };
  std::vector<Task> tasks;
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (int s = 0; s < p.tuning.starts; ++s) tasks.push_back({r, s, {}, 0});
  const int threads =
      std::max(1, std::min<int>(o.study.threads, static_cast<int>(tasks.size())));
  parallelFor(tasks.size(), threads, [&](std::size_t t) {
    Task& task = tasks[t];
    const auto begin = std::chrono::steady_clock::now();
    const ControllerRow& row = p.controllers[rows[task.row]];
    const std::vector<TuningParameter>& q = parameters[task.row];
    std::vector<double> x0;
    for (const TuningParameter& param : q) x0.push_back(param.start);
    if (task.start > 0) {  // seeded uniform starts inside the bounds
      std::mt19937 rng(p.tuning.seed + 1000003u * static_cast<unsigned>(task.row) +
                       static_cast<unsigned>(task.start));
      for (std::size_t i = 0; i < q.size(); ++i)
        x0[i] = std::uniform_real_distribution<double>(q[i].lower, q[i].upper)(rng);
    }
    const std::string name =
        row.label() + " (start " + std::to_string(task.start + 1) + ")";
    progress("tuning " + name + ": " + std::to_string(q.size()) + " parameters");
    task.found = minimiseBounded(
        [&](const std::vector<double>& x) {
          return tuningObjective(source, eq.source, withParameters(row, q, x), p,
                                 result.reference);
        },
        q, x0, p.tuning,
        [&](int evaluations, double best) {
          progress("  " + name + ": " + std::to_string(evaluations) + "/" +
                   std::to_string(p.tuning.max_evaluations) + " simulations, best MSE " +
                   formatCell(best, "%.3f") + " deg^2");
        });
    task.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  });

  result.tuned = p;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    TunedRow tuned;
    tuned.before = p.controllers[rows[r]];
    tuned.parameters = parameters[r];
    const Task* best = nullptr;
    for (const Task& t : tasks) {
      if (t.row != r) continue;
      tuned.evaluations += t.found.evaluations;
      tuned.wall_time_s += t.wall_time_s;
      if (best == nullptr || t.found.value < best->found.value) best = &t;
    }
    tuned.best_start = best->start;
    tuned.found = best->found.x;
    tuned.after = withParameters(tuned.before, tuned.parameters, tuned.found);
    result.evaluations += tuned.evaluations;
    progress("scoring " + tuned.before.label() + " before and after on both arms");
    tuned.source_before = score(source, eq.source, tuned.before, p, result.reference);
    tuned.source_after = score(source, eq.source, tuned.after, p, result.reference);
    tuned.target_before = score(target, eq.target, tuned.before, p, result.reference);
    tuned.target_after = score(target, eq.target, tuned.after, p, result.reference);
    result.tuned.controllers[rows[r]] = tuned.after;
    result.rows.push_back(std::move(tuned));
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time)
          .count();
  result.markdown = tuningMarkdown(result, p, o, threads);
  if (!o.study.out_dir.empty()) {
    writeTextFile(o.study.out_dir + "/tuning.md", result.markdown);
    writeTextFile(o.study.out_dir + "/tuning.csv", tuningCsv(result, p));
    writeTextFile(o.study.out_dir + "/tuned_protocol.json",
                  kistemakerProtocolToJson(result.tuned).dump(1) + "\n");
  }
  return result;
}

}  // namespace ehtm
