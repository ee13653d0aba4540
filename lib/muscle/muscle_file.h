#pragma once
// The muscle file format (JSON, SI units), declared once in a field table
// (muscleTable(), activationTable()): field names are the paper's symbols;
// F_max, l_CEopt, l_SEE0 are required, every other field takes the paper's
// Table 1 value when left out (dF_SEE0: 0.4 F_max, Eq. 2), and "activation"
// is an object with "model" and that model's fields (left out: simplified
// Hatze with Table 1 values, the paper's recommendation). A field the format
// does not know, or one the chosen activation model does not use, is an
// error naming the file, the field, the value and the allowed range.

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "common/enum_names.h"
#include "common/field_table.h"
#include "muscle/muscle_parameters.h"

namespace ehtm {

/// "zajac", "hatze", "hatze_simplified", "constant".
const EnumNames<ActivationModel>& activationModelNames();

/// The muscle's fields (the activation object is read by activationTable).
const FieldTable<MuscleParameters>& muscleTable();
/// The fields of one activation model (including "model").
const FieldTable<ActivationParameters>& activationTable(ActivationModel model);
/// The muscle format's documentation: the muscle table and each activation table.
std::string muscleFormatMarkdown();

/// Reads and validates; `context` (a file name, maybe with a path inside it)
/// starts every error message.
MuscleParameters muscleParametersFromJson(const nlohmann::json& j,
                                          const std::string& context);

/// Every field, including the defaulted ones; reads back to the same values.
nlohmann::json muscleParametersToJson(const MuscleParameters& p);

MuscleParameters readMuscleFile(const std::string& path);

}  // namespace ehtm
