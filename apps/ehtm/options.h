#pragma once
// Command-line options bound to a field of a library table: the option's
// help (the field's description, unit, default and range) comes from the
// table, and its value is read through the table, with the same checks and
// messages as a file, naming the option. Nothing about a field is said twice.

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/field_table.h"

namespace ehtm::cli {

/// The JSON value a command-line text stands for: a finite number, true or
/// false, a comma-separated list of numbers (for list fields), or a string.
nlohmann::json optionValue(const std::string& text, bool list);

template <class T>
CLI::Option* addFieldOption(CLI::App* cmd, const std::string& option,
                            const FieldTable<T>& table, const std::string& field,
                            T& target) {
  const auto& f = table.field(field);
  const bool list = f.type == "array of numbers";
  std::string help = f.doc + (f.unit == "-" ? "" : " [" + f.unit + "]") + "; " +
                     f.allowed + "; default " + f.default_text + " (" + f.name + ")";
  return cmd->add_option_function<std::string>(
      option,
      [&table, &target, field, option, list](const std::string& text) {
        table.readField(field, optionValue(text, list), target, option);
      },
      help);
}

/// An option applied later, to a struct read from a file after parsing (the
/// file's value stands unless the option is given): returns the function that
/// applies it, through the table, naming the option. Lists of strings are
/// comma separated.
template <class T>
std::function<void(T&)> addFieldOverride(CLI::App* cmd, const std::string& option,
                                         const FieldTable<T>& table,
                                         const std::string& field) {
  const auto& f = table.field(field);
  auto text = std::make_shared<std::string>();
  auto given = std::make_shared<bool>(false);
  const std::string help = f.doc + (f.unit == "-" ? "" : " [" + f.unit + "]") + "; " +
                           f.allowed + "; default: the protocol's (" + f.name + ")";
  cmd->add_option_function<std::string>(
      option,
      [text, given](const std::string& value) {
        *text = value;
        *given = true;
      },
      help);
  return [&table, field, option, text, given, type = f.type](T& target) {
    if (!*given) return;
    nlohmann::json value;
    if (type == "array of strings") {
      value = nlohmann::json::array();
      std::size_t begin = 0;
      while (begin <= text->size()) {
        const std::size_t comma = std::min(text->find(',', begin), text->size());
        if (comma > begin) value.push_back(text->substr(begin, comma - begin));
        begin = comma + 1;
      }
      if (value
              .empty())  // "" is no list, not "all": leave the option out for the default
        throw InputError(option + ": no names given (leave the option out for " +
                         table.field(field).default_text + ")");
    } else {
      value = optionValue(*text, type == "array of numbers");
    }
    table.readField(field, value, target, option);
  };
}

/// A flag that sets a boolean field to true.
template <class T>
CLI::Option* addFieldFlag(CLI::App* cmd, const std::string& option,
                          const FieldTable<T>& table, const std::string& field,
                          T& target) {
  const auto& f = table.field(field);
  return cmd->add_flag_callback(
      option,
      [&table, &target, field, option] { table.readField(field, true, target, option); },
      f.doc + " (" + f.name + ")");
}

/// A progress callback printing each line to stderr with the seconds since
/// now ("[  1.23 s] line"); empty (no progress) if quiet.
std::function<void(const std::string&)> progressPrinter(bool quiet);

/// "45,95,145" -> numbers; InputError naming `option` otherwise.
std::vector<double> parseNumberList(const std::string& text, const std::string& option);

/// The command group `name` (`ehtm export`, `ehtm import`: one command per
/// other program below it), made on first use.
CLI::App* commandGroup(CLI::App& app, const std::string& name, const std::string& help);

}  // namespace ehtm::cli
