#pragma once
// Arm runs as a report document (report/report_page.h): their signals over
// time (angle, angular velocity, and per muscle STIM, activation and force,
// thinned for drawing) and the arm moving, drawn from the model's geometry
// (arm/arm_figure.h) at the run's own angle at each frame. The numbers in
// tables come from the whole runs; only what is drawn is thinned.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "arm/arm_model.h"
#include "common/csv_table.h"
#include "common/time_series.h"

namespace ehtm {

struct ReportRun {
  std::string name;         ///< as the page shows it
  const ArmModel* model{};  ///< the arm it ran on
  const TimeSeries*
      series{};  ///< t [s], angle_deg, omega_deg_s, <id>_stim, <id>_q, <id>_F_MTU
};

struct ReportReference {
  std::string name;
  std::vector<double> t_s, angle_deg;
};

/// At most this many arm frames in one report (over all its runs): a page
/// beyond it would be too large to open.
constexpr double kMaxReportFrames = 2e5;

struct ReportSettings {
  double frame_step_s{0.05};  ///< the animation's time between frames
  int plot_points{400};       ///< at most this many points per drawn line
};

/// The document's "series" and "animation" parts; InputError naming the run
/// if its series lacks t or angle_deg.
nlohmann::json armRunsReport(const std::vector<ReportRun>& runs,
                             const std::optional<ReportReference>& reference,
                             const ReportSettings& settings = {});

/// A table for the document: numbers where a cell reads as one, else text,
/// an empty cell as null.
nlohmann::json reportTable(const std::string& title, const CsvTable& table);

}  // namespace ehtm
