#pragma once
// The Kistemaker study as one report page (report/report_page.h): its table,
// every row's signals on both arms beside the reference, and each row's arm
// moving. Written by the study beside table.md, or later from its folder.

#include <string>

#include "experiment/kistemaker_study.h"

namespace ehtm {

/// report.html from a study just run.
void writeKistemakerReport(const KistemakerStudyResult& result, const ArmModel& source,
                           const ArmModel& target, const std::string& path);

/// report.html from a study's folder (table.csv, reference.csv and
/// <arm>_<row>.csv as the study writes them); the arms are the models whose
/// protocol labels the table names. InputError naming a missing or bad file.
void writeKistemakerReportFromFolder(const std::string& dir, const KistemakerProtocol& p,
                                     const ArmModel& source, const ArmModel& target,
                                     const std::string& path);

}  // namespace ehtm
