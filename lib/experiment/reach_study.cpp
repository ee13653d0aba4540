#include "experiment/reach_study.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "common/field_table.h"
#include "common/format_cell.h"
#include "common/input_error.h"
#include "common/output_file.h"
#include "common/parallel_for.h"
#include "common/simulation_error.h"
#include "experiment/command_schedule.h"
#include "multibody/model_run.h"
#include "optimise/static_model.h"
#include "report/report_page.h"

namespace ehtm {

namespace {

bool samePosture(const NamedPosture& a, const NamedPosture& b) {
  if (a.size() != b.size()) return false;
  for (const auto& [name, value] : a) {
    const auto it = b.find(name);
    if (it == b.end() || std::fabs(it->second - value) > 1e-9) return false;
  }
  return true;
}

const EquilibriumPoint& equilibriumAt(const EquilibriumSet& eps, const NamedPosture& p) {
  for (const EquilibriumPoint& e : eps.equilibria)
    if (samePosture(e.posture_deg, p)) return e;
  std::string text;
  for (const auto& [name, value] : p)
    text += (text.empty() ? "" : ", ") + name + " " + formatNumber(value);
  throw InputError("the equilibria of " + eps.model + " have no point at the posture " +
                   text);
}

double gain(const std::map<std::string, double>& by_muscle, const std::string& muscle,
            double row_value, double protocol_value) {
  const auto it = by_muscle.find(muscle);
  if (it != by_muscle.end()) return it->second;
  return std::isnan(row_value) ? protocol_value : row_value;
}

// The coordinate's value and speed columns in a run's rows.
std::size_t valueColumn(int c) {
  return 1 + 2 * static_cast<std::size_t>(c);
}

ReachRowScore scoreRow(const ReachResult& r, const ReachRowResult& run,
                       const ReachProtocol& p) {
  ReachRowScore s;
  const std::size_t n = r.coordinates.size(), steps = p.switch_times_s.size();
  s.peak_speed_deg_s.assign(n, {});
  s.settling_time_s.assign(steps, 0.0);
  s.hold_error_deg.assign(steps, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    s.mse_deg2.push_back(meanSquaredError(run.coordinate_deg[i], r.reference_deg[i], 0.0,
                                          p.end_time_s, p.score_dt_s));
    s.combined_mse_deg2 += s.mse_deg2.back() / static_cast<double>(n);
  }
  for (std::size_t k = 0; k < steps; ++k) {
    const double t0 = p.switch_times_s[k], t1 = t0 + reachStepDuration(p, k);
    for (std::size_t i = 0; i < n; ++i) {
      const double target = p.postures[k + 1].at(r.coordinates[i]);
      s.peak_speed_deg_s[i].push_back(peakAbs(run.speed_deg_s[i], t0, t1));
      const double settle =
          settlingTime(run.coordinate_deg[i], target, p.settling_band_deg, t0, t1);
      s.settling_time_s[k] = settle < 0 || std::isnan(s.settling_time_s[k])
                                 ? NAN
                                 : std::max(s.settling_time_s[k], settle);
      const Signal& q = run.coordinate_deg[i];
      for (std::size_t j = 0; j < q.t.size(); ++j)
        if (q.t[j] >= t1 - kReachHoldWindow_s - 1e-12 && q.t[j] <= t1 + 1e-12)
          s.hold_error_deg[k] =
              std::max(s.hold_error_deg[k], std::fabs(q.value[j] - target));
    }
  }
  return s;
}

std::string tableCsv(const ReachResult& r) {
  std::string text = "controller";
  for (const ReachColumn& c : reachColumns(r)) text += "," + c.name;
  text += "\n";
  for (const ReachRowResult& row : r.rows) {
    text += row.row.label();
    for (double v : reachValues(r, row.score)) text += "," + formatCell(v, "%.9g");
    text += "\n";
  }
  return text;
}

std::string tableMarkdown(const ReachResult& r, const ReachProtocol& p) {
  const std::vector<ReachColumn> columns = reachColumns(r);
  std::string md = "# Reach study: " + r.model + "\n\n";
  md += "Postures (deg):";
  for (std::size_t k = 0; k < p.postures.size(); ++k) {
    md += k ? " ->" : "";
    for (const auto& [name, value] : p.postures[k])
      md += " " + name + " " + formatNumber(value);
  }
  md += "; switches at";
  for (double t : p.switch_times_s) md += " " + formatNumber(t);
  md += " s; minimum-jerk reference steps of " + formatNumber(p.movement_duration_s) +
        " s; kp " + formatNumber(p.kp) + ", kd " + formatNumber(p.kd_s) + " s, delay " +
        formatNumber(p.delay_s * 1e3) + " ms; gravity " + (r.eps.gravity ? "on" : "off") +
        "; integrator " + integratorNames().name(p.integrator.kind) + ".\n\n";
  md += "| controller |";
  for (const ReachColumn& c : columns) md += " " + c.title + " |";
  md += "\n|---|";
  for (std::size_t i = 0; i < columns.size(); ++i) md += "---:|";
  md += "\n| reference |";
  std::size_t col = 0;
  for (std::size_t i = 0; i < r.coordinates.size() + 1; ++i, ++col) md += " 0 |";
  for (std::size_t i = 0; i < r.coordinates.size(); ++i)
    for (double v : r.reference_peak_speed_deg_s[i])
      md += " " + formatCell(v, "%.1f") + " |", ++col;
  for (; col < columns.size(); ++col) md += " - |";
  md += "\n";
  for (const ReachRowResult& row : r.rows) {
    md += "| " + row.row.label() + " |";
    for (double v : reachValues(r, row.score)) {
      const std::string cell = formatCell(v, "%.4g");
      md += " " + (cell.empty() ? std::string("-") : cell) + " |";
    }
    md += "\n";
  }
  md += "\nSettling: every free coordinate within " + formatNumber(p.settling_band_deg) +
        " deg of its target to the step's end (-: never). Hold error: the largest "
        "distance of any free coordinate from its target over the last " +
        formatNumber(kReachHoldWindow_s) + " s of the step.\n";
  return md;
}

nlohmann::json reportDocument(const ReachResult& r) {
  using nlohmann::json;
  json doc;
  doc["title"] = "Reach study: " + r.model;
  doc["subtitle"] =
      "each free coordinate under every controller row beside its "
      "minimum-jerk reference";
  json table;
  table["title"] = "Scores";
  table["columns"] = json::array({"controller"});
  for (const ReachColumn& c : reachColumns(r)) table["columns"].push_back(c.title);
  table["rows"] = json::array();
  for (const ReachRowResult& row : r.rows) {
    json cells = json::array({row.row.label()});
    for (double v : reachValues(r, row.score)) {
      if (std::isfinite(v))
        cells.push_back(v);
      else
        cells.push_back("-");
    }
    table["rows"].push_back(cells);
  }
  doc["tables"] = json::array({table});
  doc["figures"] = json::array();
  const auto trace = [](const std::string& name, const Signal& s, bool dashed) {
    json t{{"type", "scatter"}, {"mode", "lines"}, {"name", name}};
    json x = json::array(), y = json::array();
    const std::size_t stride = std::max<std::size_t>(1, s.t.size() / 600);
    for (std::size_t j = 0; j < s.t.size(); j += stride) {
      x.push_back(s.t[j]);
      y.push_back(s.value[j]);
    }
    t["x"] = x;
    t["y"] = y;
    if (dashed) t["line"] = {{"dash", "dash"}, {"color", "black"}};
    return t;
  };
  for (std::size_t i = 0; i < r.coordinates.size(); ++i) {
    json angle{{"title", r.coordinates[i]}, {"x_label", "t (s)"}, {"y_label", "deg"}};
    angle["data"] = json::array({trace("reference", r.reference_deg[i], true)});
    json speed{{"title", r.coordinates[i] + ": speed"},
               {"x_label", "t (s)"},
               {"y_label", "deg/s"}};
    speed["data"] = json::array();
    for (const ReachRowResult& row : r.rows) {
      angle["data"].push_back(trace(row.row.label(), row.coordinate_deg[i], false));
      speed["data"].push_back(trace(row.row.label(), row.speed_deg_s[i], false));
    }
    doc["figures"].push_back(angle);
    doc["figures"].push_back(speed);
  }
  return doc;
}

}  // namespace

ModelProtocol reachRunProtocol(const MultibodyModel& model, const EquilibriumSet& eps,
                               const ControllerRow& row, const ReachProtocol& p) {
  const std::string rctx = "reach protocol: controller row '" + row.label() + "'";
  for (const auto* by : {&row.kp_by_group, &row.kd_s_by_group})
    for (const auto& item : *by)
      if (model.muscleIndex(item.first) < 0)
        throw InputError(rctx + ": field '" +
                         (by == &row.kp_by_group ? "kp_by_group" : "kd_s_by_group") +
                         "' names \"" + item.first + "\", which is not a muscle of " +
                         model.source);
  std::vector<const EquilibriumPoint*> eq;
  for (const NamedPosture& posture : p.postures)
    eq.push_back(&equilibriumAt(eps, posture));
  ModelProtocol run;
  run.start_posture =
      modelPosture(model, p.postures.front(), "reach protocol: postures[0]");
  run.duration_s = p.end_time_s;
  run.dt_out_s = p.dt_out_s;
  run.integrator = p.integrator;
  run.gravity = eps.gravity;
  run.initial_activation = InitialActivation::kSteady;
  for (const ModelMuscle& m : model.muscles) {
    std::vector<double> stim, lambda;
    for (const EquilibriumPoint* e : eq) {
      stim.push_back(e->stimulation.at(m.name));
      lambda.push_back(e->lambda_m.at(m.name));
    }
    ControllerParameters c;
    c.type = row.type;
    if (row.command == CommandForm::kShift) {
      c.stim_open = switching(stim, p.switch_times_s);
      const double shift = std::isnan(row.lambda_shift_duration_s)
                               ? p.lambda_shift_duration_s
                               : row.lambda_shift_duration_s;
      c.lambda_m = shifting(lambda, p.switch_times_s, shift);
    } else {
      c.stim_open = intermittentPieces(stim, p.switch_times_s, row.intermittent, true);
      c.lambda_m = intermittentPieces(lambda, p.switch_times_s, row.intermittent, false);
      if (row.type != ControllerType::kAlpha && !(c.lambda_m.minValue() > 0))
        throw outOfRange(rctx + " (muscle " + m.name + ")", "intermittent.levels",
                         c.lambda_m.minValue(), "levels whose lambda pieces stay > 0 m");
    }
    c.kp = gain(row.kp_by_group, m.name, row.kp, p.kp);
    c.kd_s = gain(row.kd_s_by_group, m.name, row.kd_s, p.kd_s);
    c.delay_s = p.delay_s;
    validate(c, rctx + ": muscle " + m.name);
    run.controllers.push_back(c);
  }
  return run;
}

std::vector<ReachColumn> reachColumns(const ReachResult& r) {
  std::vector<ReachColumn> c{{"mse_deg2", "MSE, mean (deg^2)"}};
  for (const std::string& q : r.coordinates)
    c.push_back({q + "_mse_deg2", "MSE " + q + " (deg^2)"});
  const std::size_t steps = r.reference_peak_speed_deg_s.empty()
                                ? 0
                                : r.reference_peak_speed_deg_s.front().size();
  for (const std::string& q : r.coordinates)
    for (std::size_t k = 0; k < steps; ++k) {
      const std::string n = std::to_string(k + 1);
      c.push_back({q + "_peak_speed_step" + n + "_deg_s",
                   "peak speed " + q + " step " + n + " (deg/s)"});
    }
  for (std::size_t k = 0; k < steps; ++k) {
    const std::string n = std::to_string(k + 1);
    c.push_back({"settling_time_step" + n + "_s", "settling step " + n + " (s)"});
  }
  for (std::size_t k = 0; k < steps; ++k) {
    const std::string n = std::to_string(k + 1);
    c.push_back({"hold_error_step" + n + "_deg", "hold error step " + n + " (deg)"});
  }
  return c;
}

std::vector<double> reachValues(const ReachResult&, const ReachRowScore& s) {
  std::vector<double> v{s.combined_mse_deg2};
  v.insert(v.end(), s.mse_deg2.begin(), s.mse_deg2.end());
  for (const std::vector<double>& peaks : s.peak_speed_deg_s)
    v.insert(v.end(), peaks.begin(), peaks.end());
  v.insert(v.end(), s.settling_time_s.begin(), s.settling_time_s.end());
  v.insert(v.end(), s.hold_error_deg.begin(), s.hold_error_deg.end());
  return v;
}

ReachResult runReachStudy(const ModelFile& file, const ReachProtocol& p,
                          const ReachOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const MultibodyModel& model = file.model;
  if (!(o.threads >= 1)) throw outOfRange("reach", "threads", o.threads, "[1, inf)");
  for (std::size_t k = 0; k < p.postures.size(); ++k)
    modelPosture(model, p.postures[k],
                 "reach protocol: postures[" + std::to_string(k) + "]");
  const std::filesystem::path dir(o.out_dir);
  if (!o.out_dir.empty()) {
    makeOutputFolder(o.out_dir);
    checkWritable((dir / "table.md").string());
    for (const ControllerRow& row : p.controllers)
      checkWritable((dir / (row.label() + ".csv")).string());
  }

  ReachResult r;
  r.model = model.name;
  for (int c : freeCoordinates(model)) r.coordinates.push_back(model.coordinates[c].name);
  if (o.equilibria) {
    r.eps = *o.equilibria;
  } else {
    SearchOptions search = p.optimisation;
    search.threads = o.threads;
    search.quiet = o.quiet;
    search.integrator = p.integrator;
    const SearchReport found = findModelEquilibria(model, file.muscles, p.postures,
                                                   search, "reach protocol: postures");
    r.eps = found.eps;
    r.equilibria_wall_s = found.wall_time_s;
    if (!o.out_dir.empty()) writeEpsFile(r.eps, (dir / "eps.json").string());
    if (!found.all_verified)
      throw SimulationError(
          "an equilibrium did not hold in simulation (Eqs. 10, 11)" +
          (o.out_dir.empty() ? std::string() : "; see " + (dir / "eps.json").string()));
  }
  std::vector<ModelProtocol> runs;
  for (const ControllerRow& row : p.controllers)
    runs.push_back(reachRunProtocol(model, r.eps, row, p));

  const std::size_t n = r.coordinates.size();
  for (std::size_t i = 0; i < n; ++i) {
    const MinimumJerkTrajectory ref = reachReference(p, r.coordinates[i]);
    Signal s;
    const long samples = std::lround(p.end_time_s / p.dt_out_s);
    for (long k = 0; k <= samples; ++k) {
      const double t = std::min(p.end_time_s, static_cast<double>(k) * p.dt_out_s);
      s.t.push_back(t);
      s.value.push_back(ref.value(t));
    }
    r.reference_deg.push_back(s);
    r.reference_peak_speed_deg_s.emplace_back();
    for (std::size_t k = 0; k < p.switch_times_s.size(); ++k) {
      const double mid = p.switch_times_s[k] + 0.5 * p.movement_duration_s;
      r.reference_peak_speed_deg_s.back().push_back(std::fabs(ref.velocity(mid)));
    }
  }
  if (!o.out_dir.empty()) {
    std::vector<std::string> columns{"t_s"};
    for (const std::string& c : r.coordinates) columns.push_back(c + "_deg");
    CsvFile csv((dir / "reference.csv").string(), columns);
    for (std::size_t k = 0; k < r.reference_deg.front().t.size(); ++k) {
      std::vector<double> row{r.reference_deg.front().t[k]};
      for (const Signal& s : r.reference_deg) row.push_back(s.value[k]);
      csv.row(row);
    }
    csv.commit();
  }

  const std::vector<int> free = freeCoordinates(model);
  r.rows.resize(p.controllers.size());
  parallelFor(p.controllers.size(), o.threads, [&](std::size_t i) {
    ReachRowResult& row = r.rows[i];
    row.row = p.controllers[i];
    row.coordinate_deg.resize(n);
    row.speed_deg_s.resize(n);
    const auto collect = [&](const std::vector<double>& values) {
      for (std::size_t c = 0; c < n; ++c) {
        row.coordinate_deg[c].t.push_back(values[0]);
        row.coordinate_deg[c].value.push_back(values[valueColumn(free[c])]);
        row.speed_deg_s[c].t.push_back(values[0]);
        row.speed_deg_s[c].value.push_back(values[valueColumn(free[c]) + 1]);
      }
    };
    row.stats =
        o.out_dir.empty()
            ? runModel(model, file.muscles, runs[i], collect)
            : simulateModelCsv(model, file.muscles, runs[i],
                               (dir / (row.row.label() + ".csv")).string(), collect);
  });
  for (ReachRowResult& row : r.rows) row.score = scoreRow(r, row, p);
  r.markdown = tableMarkdown(r, p);
  if (!o.out_dir.empty()) {
    writeTextFile((dir / "table.md").string(), r.markdown);
    writeTextFile((dir / "table.csv").string(), tableCsv(r));
    writeReportPage(reportDocument(r), (dir / "report.html").string());
  }
  for (const ReachRowResult& row : r.rows)
    if (row.stats.failed)
      throw SimulationError("the " + row.row.label() + " run of " + model.source +
                            " failed: " + row.stats.failure);
  r.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace ehtm
