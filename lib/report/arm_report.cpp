#include "report/arm_report.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "arm/arm_figure.h"
#include "arm/eigen_vec3.h"
#include "common/input_error.h"
#include "common/units.h"

namespace ehtm {

namespace {

/// x with `digits` significant digits: what a drawing needs, and short in JSON.
double rounded(double x, int digits) {
  if (x == 0 || !std::isfinite(x)) return 0;
  const double scale = std::pow(10.0, digits - 1 - std::floor(std::log10(std::fabs(x))));
  return std::round(x * scale) / scale;
}

double tenthMm(double x_m) {
  return std::round(x_m * 1e4) / 10;
}

int columnIndex(const TimeSeries& s, const std::string& name) {
  const auto it = std::find(s.columns.begin(), s.columns.end(), name);
  return it == s.columns.end() ? -1 : static_cast<int>(it - s.columns.begin());
}

/// The row of `s` nearest to t (rows in increasing t).
std::size_t nearestRow(const TimeSeries& s, double t) {
  const auto it =
      std::lower_bound(s.rows.begin(), s.rows.end(), t,
                       [](const std::vector<double>& r, double x) { return r[0] < x; });
  if (it == s.rows.end()) return s.rows.size() - 1;
  const std::size_t i = static_cast<std::size_t>(it - s.rows.begin());
  return i > 0 && t - s.rows[i - 1][0] < (*it)[0] - t ? i - 1 : i;
}

nlohmann::json flatMm(const std::vector<Eigen::Vector3d>& points,
                      const Eigen::Vector3d& origin) {
  nlohmann::json out = nlohmann::json::array();
  for (const Eigen::Vector3d& p : points) {
    for (int k = 0; k < 3; ++k) out.push_back(tenthMm(p[k] - origin[k]));
  }
  return out;
}

struct PlotColumn {
  const char* suffix;  ///< after "<id>_" for a muscle's column, else the whole name
  const char* title;
  const char* y_label;
  bool per_muscle;
};
constexpr PlotColumn kPlots[] = {
    {"angle_deg", "Elbow angle", "angle [deg]", false},
    {"omega_deg_s", "Angular velocity", "omega [deg/s]", false},
    {"_stim", "STIM (neural excitation)", "STIM [-]", true},
    {"_q", "Activation", "q [-]", true},
    {"_F_MTU", "Muscle-tendon force", "F_MTU [N]", true},
};

}  // namespace

nlohmann::json armRunsReport(const std::vector<ReportRun>& runs,
                             const std::optional<ReportReference>& reference,
                             const ReportSettings& settings) {
  nlohmann::json series{{"rows", nlohmann::json::array()},
                        {"plots", nlohmann::json::array()}};
  nlohmann::json animation{{"t_s", nlohmann::json::array()},
                           {"panels", nlohmann::json::array()}};
  if (runs.empty()) return {{"series", series}, {"animation", animation}};
  std::vector<std::string> muscles;
  for (const ArmMuscle& m : runs.front().model->muscles) muscles.push_back(m.id);
  series["muscles"] = muscles;
  animation["muscles"] = muscles;

  double t_end = 0, max_force = 0;
  for (const ReportRun& run : runs) {
    const TimeSeries& s = *run.series;
    if (s.rows.empty() || columnIndex(s, "t") != 0 || columnIndex(s, "angle_deg") < 0) {
      throw InputError(run.name + ": a report needs rows with columns t and angle_deg");
    }
    t_end = std::max(t_end, s.rows.back()[0]);
    for (const std::string& id : muscles) {
      const int f = columnIndex(s, id + "_F_MTU");
      if (f < 0) continue;
      for (const std::vector<double>& r : s.rows) max_force = std::max(max_force, r[f]);
    }
  }

  // Signals over time, each line thinned to at most plot_points.
  for (const ReportRun& run : runs) {
    const TimeSeries& s = *run.series;
    const std::size_t stride = std::max<std::size_t>(
        1, (s.rows.size() + settings.plot_points - 1) / settings.plot_points);
    std::vector<std::size_t> kept;
    for (std::size_t i = 0; i < s.rows.size(); i += stride) kept.push_back(i);
    if (kept.back() != s.rows.size() - 1) kept.push_back(s.rows.size() - 1);
    nlohmann::json columns = nlohmann::json::object(), t = nlohmann::json::array();
    for (std::size_t i : kept) t.push_back(rounded(s.rows[i][0], 7));
    const auto add = [&](const std::string& name) {
      const int c = columnIndex(s, name);
      if (c < 0) return;
      nlohmann::json values = nlohmann::json::array();
      for (std::size_t i : kept) values.push_back(rounded(s.rows[i][c], 4));
      columns[name] = std::move(values);
    };
    for (const PlotColumn& p : kPlots) {
      if (!p.per_muscle) add(p.suffix);
      for (const std::string& id : muscles) {
        if (p.per_muscle) add(id + p.suffix);
      }
    }
    series["rows"].push_back({{"name", run.name}, {"t_s", t}, {"columns", columns}});
  }
  for (const PlotColumn& p : kPlots) {
    nlohmann::json plot{{"title", p.title}, {"y_label", p.y_label}};
    if (p.per_muscle) {
      plot["per_muscle_suffix"] = p.suffix;
    } else {
      plot["column"] = p.suffix;
    }
    plot["reference"] = std::string(p.suffix) == "angle_deg";
    series["plots"].push_back(plot);
  }
  if (reference) {
    nlohmann::json t = nlohmann::json::array(), v = nlohmann::json::array();
    for (std::size_t i = 0; i < reference->t_s.size(); ++i) {
      t.push_back(rounded(reference->t_s[i], 7));
      v.push_back(rounded(reference->angle_deg[i], 5));
    }
    series["reference"] = {{"name", reference->name}, {"t_s", t}, {"value", v}};
  }

  // The arm moving: each run's figure at its own angle at each frame.
  if (!(settings.frame_step_s > 0) || !(settings.plot_points >= 2)) {
    throw InputError("report: frame step " + formatNumber(settings.frame_step_s) +
                     " s and plot points " + std::to_string(settings.plot_points) +
                     " must be positive (points at least 2)");
  }
  const double frame_count = std::floor(t_end / settings.frame_step_s + 1e-9) + 1;
  if (frame_count * static_cast<double>(runs.size()) > kMaxReportFrames) {
    throw InputError("report: " + formatNumber(frame_count) + " frames for each of " +
                     std::to_string(runs.size()) + " runs exceed " +
                     formatNumber(kMaxReportFrames) +
                     " in all: choose a longer frame step than " +
                     formatNumber(settings.frame_step_s) + " s");
  }
  const int frames = static_cast<int>(frame_count);
  for (int k = 0; k < frames; ++k)
    animation["t_s"].push_back(rounded(k * settings.frame_step_s, 7));
  animation["colour"] = nlohmann::json::array(
      {{{"key", "stim"}, {"label", "STIM"}, {"unit", ""}, {"max", 1}},
       {{"key", "q"}, {"label", "activation"}, {"unit", ""}, {"max", 1}},
       {{"key", "force"},
        {"label", "force"},
        {"unit", "N"},
        {"max", max_force > 0 ? rounded(max_force, 3) : 1.0}}});
  animation["note"] =
      "Each panel is one row's arm in its sagittal plane, drawn from the model's "
      "geometry at the run's angle; the muscles are coloured by the chosen signal. "
      "Turn and tilt the view with the sliders.";
  for (const ReportRun& run : runs) {
    const TimeSeries& s = *run.series;
    const ArmModel& model = *run.model;
    const Eigen::Vector3d elbow = toEigen(model.elbow.location_m);
    const int angle = columnIndex(s, "angle_deg");
    std::vector<int> stim, q, force;
    for (const ArmMuscle& m : model.muscles) {
      stim.push_back(columnIndex(s, m.id + "_stim"));
      q.push_back(columnIndex(s, m.id + "_q"));
      force.push_back(columnIndex(s, m.id + "_F_MTU"));
    }
    const auto value = [&](const std::vector<double>& r, int c) {
      return c < 0 ? 0.0 : rounded(r[c], 3);
    };
    nlohmann::json panel{{"name", run.name},
                         {"bodies", nlohmann::json::array()},
                         {"frames", nlohmann::json::array()}};
    double radius_m = 0;
    for (int k = 0; k < frames; ++k) {
      const std::vector<double>& r = s.rows[nearestRow(s, k * settings.frame_step_s)];
      const ArmFigure figure = armFigure(model, r[angle] * kRadPerDeg);
      nlohmann::json frame{{"b", nlohmann::json::array()},
                           {"m", nlohmann::json::array()}};
      for (const FigureLine& b : figure.bodies) {
        if (k == 0) panel["bodies"].push_back(b.name);
        frame["b"].push_back(flatMm(b.points, elbow));
        for (const Eigen::Vector3d& p : b.points)
          radius_m = std::max(radius_m, (p - elbow).norm());
      }
      for (const FigureLine& m : figure.muscles) {
        frame["m"].push_back(flatMm(m.points, elbow));
        for (const Eigen::Vector3d& p : m.points)
          radius_m = std::max(radius_m, (p - elbow).norm());
      }
      nlohmann::json st = nlohmann::json::array(), qa = nlohmann::json::array(),
                     fo = nlohmann::json::array();
      for (std::size_t i = 0; i < model.muscles.size(); ++i) {
        st.push_back(value(r, stim[i]));
        qa.push_back(value(r, q[i]));
        fo.push_back(value(r, force[i]));
      }
      frame["stim"] = st;
      frame["q"] = qa;
      frame["force"] = fo;
      panel["frames"].push_back(std::move(frame));
    }
    panel["radius_mm"] = std::ceil(radius_m * 1.08e3);
    animation["panels"].push_back(std::move(panel));
  }
  return {{"series", series}, {"animation", animation}};
}

nlohmann::json reportTable(const std::string& title, const CsvTable& table) {
  nlohmann::json rows = nlohmann::json::array();
  for (const std::vector<std::string>& r : table.rows) {
    nlohmann::json row = nlohmann::json::array();
    for (const std::string& cell : r) {
      char* end = nullptr;
      const double x = std::strtod(cell.c_str(), &end);
      if (cell.empty()) {
        row.push_back(nullptr);
      } else if (end && *end == '\0' && std::isfinite(x)) {
        row.push_back(x);
      } else {
        row.push_back(cell);
      }
    }
    rows.push_back(std::move(row));
  }
  return {{"title", title}, {"columns", table.columns}, {"rows", rows}};
}

}  // namespace ehtm
