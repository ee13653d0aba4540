# Writes the report page's template and script into a C++ source as raw
# string literals, so that the program carries its page (cmake -P).
file(READ ${HTML} html)
file(READ ${JS} js)
file(WRITE ${OUT}.tmp
  "// Generated from lib/report/report_page.html and report_page.js; do not edit.\n"
  "namespace ehtm::report_text {\n"
  "extern const char* const kPageHtml = R\"EHTM_PAGE(${html})EHTM_PAGE\";\n"
  "extern const char* const kPageScript = R\"EHTM_PAGE(${js})EHTM_PAGE\";\n"
  "}\n")
file(RENAME ${OUT}.tmp ${OUT})
