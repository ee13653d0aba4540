#pragma once
// One self-contained HTML page from a report document: the page's own
// script and plotly.js (Debian's python3-plotly, minified at build time)
// inlined, the document as JSON inside it. It opens from disk with no
// network and no server. The document (what arm_report.h and the Python
// study report build):
//
//   title, subtitle                  text
//   tables    [{title, columns, rows: [[number | text]]}]   sortable
//   series    {rows: [{name, t_s, columns: {column: values}}],
//              reference: {name, t_s, value} (optional),
//              muscles: [ids], plots: [{title, y_label, column | per_muscle_suffix,
//              reference: bool}]}     one line per row; rows toggled on and off
//   animation {t_s, muscles, colour: [{key, label, unit, max}], note,
//              panels: [{name, radius_mm, bodies: [names],
//                        frames: [{b: [[x,y,z,...] per body], m: [[...] per muscle],
//                                  <colour key>: [value per muscle]}]}]}
//             positions in mm; each panel one row's arm
//   figures   [{title, x_label, y_label, data: [plotly traces], layout}]

#include <nlohmann/json.hpp>
#include <string>

namespace ehtm {

/// Where plotly.js is read from: $EHTM_PLOTLY_JS if set, else the build's
/// minified copy.
std::string plotlyJsPath();

/// The page's text.
std::string reportPageHtml(const nlohmann::json& document);
/// Writes it (under a temporary name, renamed when complete).
void writeReportPage(const nlohmann::json& document, const std::string& path);

}  // namespace ehtm
