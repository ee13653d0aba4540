#pragma once
// Every input format's documentation, from the formats' own field tables:
// what `ehtm formats` prints and docs/formats.md holds
// (a test fails when they differ).

#include <string>

namespace ehtm {

std::string allFormatsMarkdown();

}  // namespace ehtm
