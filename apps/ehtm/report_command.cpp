// `ehtm report`: one self-contained report.html (report/report_page.h) of a
// Kistemaker study's folder, or of `ehtm simulate` runs on one model.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "common/csv_table.h"
#include "common/input_error.h"
#include "ehtm/commands.h"
#include "experiment/kistemaker_page.h"
#include "report/arm_report.h"
#include "report/report_page.h"

namespace ehtm::cli {

namespace {

struct ReportOptions {
  std::vector<std::string> inputs;
  std::string out, model;
  KistemakerInputs study;
  ReportSettings settings;
};

void runsReport(const ReportOptions& o, const std::string& out) {
  if (o.model.empty()) {
    throw InputError("--model: required for run CSV files (" + o.inputs.front() +
                     "): the arm they ran on");
  }
  const ArmModel model = readArmModel(o.model);
  std::vector<TimeSeries> series;
  series.reserve(o.inputs.size());
  std::vector<ReportRun> runs;
  for (const std::string& path : o.inputs) {
    series.push_back(readTimeSeriesCsv(path));
    runs.push_back({std::filesystem::path(path).stem().string(), &model, &series.back()});
  }
  nlohmann::json doc = armRunsReport(runs, std::nullopt, o.settings);
  doc["title"] = model.name + ": " + std::to_string(runs.size()) + " run" +
                 (runs.size() == 1 ? "" : "s");
  doc["subtitle"] = "ehtm simulate runs on " + o.model;
  writeReportPage(doc, out);
}

}  // namespace

void addReportCommand(CLI::App& app) {
  auto o = std::make_shared<ReportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "One self-contained report.html (opens from disk, no network): the table, the arm "
      "moving (play, pause, speed, time slider, a view to turn), and angle, angular "
      "velocity, STIM, activation and force over time, rows toggled on and off. Of a "
      "Kistemaker study's folder (ehtm kistemaker --out DIR writes one too), or of "
      "ehtm simulate CSV files on one --model.");
  cmd->add_option("inputs", o->inputs,
                  "a study folder, or one or more run CSV files (ehtm simulate --out)")
      ->required();
  cmd->add_option(
      "--out", o->out,
      "the page (default: DIR/report.html, or the first CSV's name with .html)");
  cmd->add_option("--model", o->model, "the arm model the run CSV files ran on");
  addKistemakerInputOptions(cmd, &o->study);
  cmd->add_option("--frame-step", o->settings.frame_step_s,
                  "time between the animation's frames [s]")
      ->check(CLI::Range(0.001, 1.0))
      ->capture_default_str();
  cmd->add_option("--plot-points", o->settings.plot_points,
                  "at most this many points per drawn line (tables use every row)")
      ->check(CLI::Range(10, 100000))
      ->capture_default_str();
  cmd->callback([o] {
    namespace fs = std::filesystem;
    const bool folder = o->inputs.size() == 1 && fs::is_directory(o->inputs.front());
    const std::string out =
        !o->out.empty() ? o->out
        : folder        ? o->inputs.front() + "/report.html"
                        : fs::path(o->inputs.front()).replace_extension(".html").string();
    if (folder) {
      const KistemakerProtocol p = readKistemakerProtocol(o->study.protocol);
      const ArmModel source = readArmModel(o->study.source_model);
      const ArmModel target = readArmModel(o->study.target_model);
      writeKistemakerReportFromFolder(o->inputs.front(), p, source, target, out);
    } else {
      for (const std::string& path : o->inputs) {
        if (fs::is_directory(path)) {
          throw InputError(path +
                           ": a folder; give one study folder alone, or run CSV files");
        }
      }
      runsReport(*o, out);
    }
    std::printf("wrote %s\n", out.c_str());
  });
}

}  // namespace ehtm::cli
