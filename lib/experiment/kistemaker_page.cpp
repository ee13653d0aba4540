#include "experiment/kistemaker_page.h"

#include "common/csv_table.h"
#include "common/input_error.h"
#include "common/output_file.h"
#include "experiment/kistemaker_report.h"
#include "report/arm_report.h"
#include "report/report_page.h"

namespace ehtm {

namespace {

nlohmann::json document(const CsvTable& table, const std::vector<ReportRun>& runs,
                        const ReportReference& reference) {
  nlohmann::json doc = armRunsReport(runs, reference);
  doc["title"] = "Fast elbow movements (Kistemaker et al. 2006)";
  doc["subtitle"] =
      "Each controller row on both arms against the reference: the scores, the arm "
      "moving, and the signals over time. ehtm kistemaker; results beside this page.";
  doc["tables"] = nlohmann::json::array({reportTable("Scores (table.csv)", table)});
  return doc;
}

ReportReference reference(const Signal& s) {
  return {"reference", s.t, s.value};
}

}  // namespace

void writeKistemakerReport(const KistemakerStudyResult& result, const ArmModel& source,
                           const ArmModel& target, const std::string& path) {
  std::vector<ReportRun> runs;
  for (std::size_t a = 0; a < result.arms.size(); ++a) {
    for (const KistemakerControllerResult& c : result.arms[a].runs) {
      runs.push_back({result.arms[a].label + " " + c.controller.label(),
                      a == 0 ? &source : &target, &c.series});
    }
  }
  const CsvTable table = parseCsvTable(kistemakerTableCsv(result), "table.csv");
  writeReportPage(document(table, runs, reference(result.reference)), path);
}

void writeKistemakerReportFromFolder(const std::string& dir, const KistemakerProtocol& p,
                                     const ArmModel& source, const ArmModel& target,
                                     const std::string& path) {
  const std::string table_path = dir + "/table.csv";
  const CsvTable table = readCsvTable(table_path);
  const std::size_t arm_column = table.column("arm", table_path),
                    row_column = table.column("controller", table_path);
  std::vector<TimeSeries> series;
  series.reserve(table.rows.size());
  std::vector<ReportRun> runs;
  for (const std::vector<std::string>& r : table.rows) {
    const std::string& arm = r[arm_column];
    const ArmModel* model = arm == p.source_arm.label   ? &source
                            : arm == p.target_arm.label ? &target
                                                        : nullptr;
    if (!model) {
      throw InputError(table_path + ": arm '" + arm + "' is neither of the protocol's (" +
                       p.source_arm.label + ", " + p.target_arm.label + ")");
    }
    if (!isFileNamePart(arm) || !isFileNamePart(r[row_column])) {
      throw InputError(table_path + ": arm '" + arm + "', controller '" + r[row_column] +
                       "': each must be " + kFileNamePartRule);
    }
    const std::string name = arm + "_" + r[row_column];
    series.push_back(readTimeSeriesCsv(dir + "/" + name + ".csv"));
    runs.push_back({arm + " " + r[row_column], model, &series.back()});
  }
  writeReportPage(document(table, runs, reference(readReferenceCsv(dir + "/reference.csv"))),
                  path);
}

}  // namespace ehtm
