#include "report/report_page.h"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/output_file.h"

namespace ehtm {

namespace report_text {
extern const char* const kPageHtml;
extern const char* const kPageScript;
}  // namespace report_text

namespace {

std::string replaced(std::string text, const std::string& marker, const std::string& by) {
  const std::size_t at = text.find(marker);
  if (at == std::string::npos) throw std::logic_error("report page: no " + marker);
  return text.replace(at, marker.size(), by);
}

/// Inside a <script> element, "</" would end it; in JSON it only occurs in
/// strings, where "<\/" means the same.
std::string scriptSafe(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (std::size_t i = 0; i < json.size(); ++i) {
    out += json[i];
    if (json[i] == '<' && i + 1 < json.size() && json[i + 1] == '/') out += '\\';
  }
  return out;
}

std::string plotlyJs() {
  const std::string path = plotlyJsPath();
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in || text.str().empty()) {
    throw std::runtime_error("the report needs plotly.js at " + path +
                             " (the build makes it from python3-plotly; scripts/setup.sh "
                             "installs that, or set EHTM_PLOTLY_JS)");
  }
  if (text.str().find("</script") != std::string::npos) {
    throw std::runtime_error(path + " holds '</script', which cannot be inlined");
  }
  return text.str();
}

}  // namespace

std::string plotlyJsPath() {
  const char* env = std::getenv("EHTM_PLOTLY_JS");
  return env && *env ? env : EHTM_PLOTLY_JS;
}

std::string reportPageHtml(const nlohmann::json& document) {
  std::string page = report_text::kPageHtml;
  page = replaced(page, "/*EHTM-SCRIPT*/", report_text::kPageScript);
  page = replaced(page, "/*EHTM-DATA*/", scriptSafe(document.dump()));
  // Last, so that no marker is looked for inside plotly.js.
  return replaced(page, "/*EHTM-PLOTLY*/", plotlyJs());
}

void writeReportPage(const nlohmann::json& document, const std::string& path) {
  writeTextFile(path, reportPageHtml(document));
}

}  // namespace ehtm
