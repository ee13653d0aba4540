#pragma once
// The settings of controller tuning (`ehtm tune`, experiment/tuning.h): which
// rows of a Kistemaker protocol to tune, the bounds of each kind of
// parameter, the derivative-free algorithm and its budget. The `tuning` block
// of a Kistemaker protocol; the starting point is the protocol's rows.

#include <string>
#include <vector>

#include "common/enum_names.h"
#include "common/field_table.h"

namespace ehtm {

/// NLopt's local derivative-free algorithms (all with bounds):
/// Rowan's Subplex (LN_SBPLX), Nelder-Mead (LN_NELDERMEAD), Powell's BOBYQA
/// (LN_BOBYQA, a quadratic model) and COBYLA (LN_COBYLA, linear models).
enum class TuningAlgorithm { kSubplex, kNelderMead, kBobyqa, kCobyla };
const EnumNames<TuningAlgorithm>& tuningAlgorithmNames();  ///< "sbplx", ...

struct TuningSettings {
  /// The rows to tune by name (empty: every row with a parameter to tune:
  /// all but the alpha row of the shift command).
  std::vector<std::string> rows;
  TuningAlgorithm algorithm{TuningAlgorithm::kSubplex};
  int max_evaluations{300};    ///< per row and start
  int starts{1};               ///< 1: from the protocol's row; more: seeded others too
  unsigned seed{1};            ///< of the extra starts
  bool per_group_gains{true};  ///< kp, kd_s per muscle group; false: one pair
  double xtol_rel{1e-4};       ///< NLopt's relative step tolerance
  std::vector<double> kp_bounds{0.5, 15.0};       ///< [-]
  std::vector<double> kd_s_bounds{0.0, 2.0};      ///< [s]
  std::vector<double> shift_bounds_s{0.0, 0.5};   ///< lambda shift duration [s]
  std::vector<double> level_bounds{-2.0, 3.0};    ///< intermittent g_j [-]
  std::vector<double> hold_bounds_s{0.005, 0.3};  ///< intermittent hold_j [s]
};

/// The `tuning` block (one table: file, options and docs).
const FieldTable<TuningSettings>& tuningTable();

/// InputError naming `context` and the field: bounds that are not [lower,
/// upper] with lower <= upper.
void validate(const TuningSettings& s, const std::string& context);

}  // namespace ehtm
