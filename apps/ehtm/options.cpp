#include "ehtm/options.h"

#include <chrono>
#include <cstdio>
#include <sstream>

#include "common/input_error.h"

namespace ehtm::cli {

namespace {
nlohmann::json scalar(const std::string& text) {
  if (text == "true") return true;
  if (text == "false") return false;
  try {
    return parseFiniteNumber(text, "");
  } catch (const InputError&) {
    return text;  // the table says what it must be
  }
}
}  // namespace

nlohmann::json optionValue(const std::string& text, bool list) {
  if (!list) return scalar(text);
  nlohmann::json out = nlohmann::json::array();
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(scalar(item));
  return out;
}

std::function<void(const std::string&)> progressPrinter(bool quiet) {
  if (quiet) return {};
  const auto start = std::chrono::steady_clock::now();
  return [start](const std::string& line) {
    const std::chrono::duration<double> t = std::chrono::steady_clock::now() - start;
    std::fprintf(stderr, "[%7.2f s] %s\n", t.count(), line.c_str());
  };
}

std::vector<double> parseNumberList(const std::string& text, const std::string& option) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) values.push_back(parseFiniteNumber(item, option));
  if (values.empty()) throw InputError(option + ": no value given");
  return values;
}

// `ehtm export ...`, `ehtm import ...`: one command per other program below them.
CLI::App* commandGroup(CLI::App& app, const std::string& name, const std::string& help) {
  for (CLI::App* sub : app.get_subcommands({}))
    if (sub->get_name() == name) return sub;
  CLI::App* group = app.add_subcommand(name, help);
  group->require_subcommand(1);
  return group;
}

}  // namespace ehtm::cli
