#pragma once
// The muscle file format (JSON, SI units). Field names are the paper's
// symbols: F_max [N], l_CEopt [m], l_SEE0 [m] (required); dW_des, dW_asc,
// nu_CEdes, nu_CEasc, A_rel0, B_rel0 [1/s], S_ecc, F_ecc, L_PEE0, nu_PEE, F_PEE,
// dU_SEEnll, dU_SEEl, dF_SEE0 [N] (default 0.4 F_max), D_SE, R_SE (default:
// Table 1), and "activation": {"model": "zajac" | "hatze" | "hatze_simplified" |
// "constant", and that model's fields: q0, tau_q [s], beta_q | q0, m [1/s],
// c [mol/l], eta [l/mol], k | q0, m, c, eta | q}. The activation object may be
// left out (simplified Hatze with Table 1 values, the paper's recommendation);
// inside it, "model" is required. A field the format does not know, or one
// the chosen activation model does not use, is an error.

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "muscle/muscle_parameters.h"

namespace ehtm {

/// Reads and validates; `context` (a file name, maybe with a path inside it)
/// starts every error message.
MuscleParameters muscleParametersFromJson(const nlohmann::json& j,
                                          const std::string& context);

/// Every field, including the defaulted ones; reads back to the same values.
nlohmann::json muscleParametersToJson(const MuscleParameters& p);

/// Parses the file; InputError names the file on a parse error.
nlohmann::json readJsonFile(const std::string& path);

MuscleParameters readMuscleFile(const std::string& path);

ActivationModel activationModelFromName(const std::string& name,
                                        const std::string& context);

}  // namespace ehtm
