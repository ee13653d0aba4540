#pragma once
// The fast elbow movements of Kistemaker et al. (2006), as in the paper's
// section 3.2: the arm rests at the first equilibrium (45 deg); at the switch
// times the controllers switch to the next equilibria (95 deg at 0 s, 145 deg
// at 1.5 s); the run ends at 3 s. Controllers: alpha (the equilibria's
// stimulations), lambda (their fibre lengths as targets), and both hybrids.
// The stimulations switch at once; the targets shift linearly over
// lambda_shift_duration_s (a virtual trajectory, so dlambda/dt enters Eq. 4).
// Scored against a reference trajectory: a documented reconstruction
// (minimum-jerk steps, experiments/kistemaker2006/README.md) unless the user
// gives measured data.
//
// Each row of the study is a controller type with a command form
// (ControllerRow):
//   shift (the paper's): at each switch the stimulations jump to the next
//     equilibrium's and the lambda targets move to its fibre lengths linearly
//     over lambda_shift_duration_s;
//   intermittent (intermittent equilibrium-point control): at each switch the
//     command is sent out in a few piecewise-constant pieces instead. With E_-
//     and E_+ the equilibria before and after the switch (each muscle's STIM
//     and lambda), piece j holds C_j = E_- + g_j (E_+ - E_-) for hold_j, and
//     then the command stays at E_+. g_j > 1 sends a command beyond the target
//     (a burst: more agonist, less antagonist), 0 < g_j < 1 part of the way,
//     g_j < 0 back past the start (a brake). The STIM pieces are clipped to
//     [0, 1] like every STIM; the lambda pieces must stay > 0.
// Kistemaker et al.'s exact intermittent scheme is not available here. The
// form follows what their abstract reports: the subjects' speed was reached
// only when the control signals were sent out intermittently, in discrete
// pieces, rather than as one continuous shift. It also follows the triphasic
// burst-brake pattern of fast single-joint movements. Piecewise-constant
// pieces, the same g_j and hold_j for every step and every muscle, scaled by
// each step's own equilibria, are the smallest such family: two numbers per
// piece, so it can be tuned (`ehtm tune`) and transferred to another arm by
// its equilibria alone.

//
// This header: the protocol and its rows (format, checks, reference).

#include <cmath>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "arm/arm_model.h"
#include "common/time_series.h"
#include "control/controller.h"
#include "experiment/minimum_jerk.h"
#include "experiment/scores.h"
#include "experiment/tuning_settings.h"
#include "optimise/equilibrium_search.h"
#include "optimise/transfer.h"
#include "sim/integrator_settings.h"

namespace ehtm {

/// One of the study's two arms: its name in file names and tables, and the
/// paper's published MSEs for it (section 3.2; by controller name, deg^2).
struct KistemakerArm {
  std::string label;
  std::map<std::string, double> paper_mse_deg2;
};

/// How a row's command moves from one equilibrium to the next (see above).
enum class CommandForm { kShift, kIntermittent };
const EnumNames<CommandForm>& commandFormNames();  ///< "shift", "intermittent"

/// The pieces of an intermittent command, the same for every step and muscle.
struct IntermittentCommand {
  std::vector<double> levels{1.5};  ///< g_j of each piece [-]: 1 is the target
  std::vector<double> hold_s{0.1};  ///< how long each piece is held [s], > 0
};

/// One row of the study: a controller type, its command form and its own
/// settings (NaN: the protocol's kp, kd_s, lambda_shift_duration_s).
struct ControllerRow {
  ControllerRow() = default;
  /// The paper's row for a type: the shift command, the protocol's gains.
  ControllerRow(ControllerType t) : type(t) {}  // NOLINT(google-explicit-constructor)
  std::string name;  ///< the row's name in tables and file names; empty: label()
  ControllerType type{ControllerType::kAlpha};
  CommandForm command{CommandForm::kShift};
  double kp{NAN};                       ///< [-]
  double kd_s{NAN};                     ///< [s]
  double lambda_shift_duration_s{NAN};  ///< [s], shift command only
  /// Gains per muscle group of the arm (a group left out: kp, kd_s).
  std::map<std::string, double> kp_by_group, kd_s_by_group;
  IntermittentCommand intermittent;

  /// name, or the type's name (prefixed "intermittent_" for that command).
  std::string label() const;
};
bool operator==(const ControllerRow& a, const ControllerRow& b);

struct KistemakerProtocol {
  double start_angle_deg{45};
  std::vector<double> target_angles_deg{95, 145};
  std::vector<double> switch_times_s{0.0, 1.5};
  double end_time_s{3.0};
  double dt_out_s{0.001};
  double kp{kDefaultKp};
  double kd_s{kDefaultKd_s};
  double delay_s{0.0};
  double movement_duration_s{0.25};  ///< of each reference step
  /// Duration of each shift of the lambda targets [s]: 0 switches them
  /// (dlambda/dt = 0 but at the switch); > 0 moves them linearly from the
  /// switch time, so that Eq. 4's speed term acts on v_CE - dlambda/dt.
  double lambda_shift_duration_s{0.0};
  double settling_band_deg{2.0};
  double score_dt_s{0.001};      ///< MSE grid
  SearchOptions optimisation{};  ///< the source arm's equilibria
  int transfer_iterations{3};
  IntegratorSettings integrator{};
  KistemakerArm source_arm;  ///< optimised (required in a file)
  KistemakerArm target_arm;  ///< transferred to, no optimiser (required in a file)
  /// The rows simulated on each arm, in the table's order.
  std::vector<ControllerRow> controllers{ControllerType::kAlpha, ControllerType::kLambda,
                                         ControllerType::kHybridKistemaker,
                                         ControllerType::kHybridStandard};

  TuningSettings tuning{};  ///< how `ehtm tune` tunes the rows

  /// start, then the targets: the equilibria the study needs.
  std::vector<double> equilibriumAngles() const;
};

/// The protocol's row of that label, or null.
const ControllerRow* findRow(const KistemakerProtocol& p, const std::string& label);

/// A row's settings as its runs use them: its gains for a muscle group (its
/// per-group value, else its own, else the protocol's) and its shift.
double rowKp(const ControllerRow& row, const KistemakerProtocol& p,
             const std::string& group);
double rowKd(const ControllerRow& row, const KistemakerProtocol& p,
             const std::string& group);
double rowShift(const ControllerRow& row, const KistemakerProtocol& p);

/// The protocol's table (its fields, for command-line options bound to them).
const FieldTable<KistemakerProtocol>& kistemakerProtocolTable();
/// A controller row's fields (the `controllers` entries that are objects).
const FieldTable<ControllerRow>& kistemakerRowTable();
/// A `controllers` list: names (a type's paper row) or row objects, no
/// reflex, labels unique; InputError naming `context`. And the list as the
/// format writes it (a row only with what differs from its type's paper row).
std::vector<ControllerRow> readControllerRows(const nlohmann::json& v,
                                              const std::string& context);
nlohmann::json controllerRowsJson(const std::vector<ControllerRow>& rows);
/// The protocol format (its field tables as Markdown).
std::string kistemakerProtocolFormatMarkdown();
/// InputError naming the file and the field.
KistemakerProtocol readKistemakerProtocol(const std::string& path);
KistemakerProtocol kistemakerProtocolFromJson(const nlohmann::json& j,
                                              const std::string& context);

/// Every field, as the file format writes it; reads back to the same protocol.
nlohmann::json kistemakerProtocolToJson(const KistemakerProtocol& p);

/// The transfer as the protocol sets it: its iterations, gains, delay and
/// integrator.
TransferSettings kistemakerTransferSettings(const KistemakerProtocol& p);

MinimumJerkTrajectory referenceTrajectory(const KistemakerProtocol& p);
/// The reference sampled on the protocol's output grid.
Signal referenceSignal(const KistemakerProtocol& p);
/// A measured reference, CSV with a header and columns t [s], angle_deg:
/// finite numbers, increasing times; InputError naming the file and row.
Signal readReferenceCsv(const std::string& path);
void writeReferenceCsv(const Signal& reference, const std::string& path);

/// InputError naming `context` and the field: the row's own settings (holds
/// that overrun the next switch, a shift that does, groups of `model` it
/// names that the model lacks).
void validateRow(const ControllerRow& row, const KistemakerProtocol& p,
                 const ArmModel* model, const std::string& context);

/// A row's own settings against the time its protocol gives it: a file
/// name, finite gains, a shift (its own, else `default_shift_s`) or holds
/// that fit in `shortest_step_s`. InputError naming `context`.
void validateRowTiming(const ControllerRow& row, double default_shift_s,
                       double shortest_step_s, const std::string& context);

/// The shortest time from a switch to the next switch or the end [s]: what
/// a shift or an intermittent command's holds must fit in.
double shortestStep(const KistemakerProtocol& p);

/// The time from switch k to the next switch or the end [s].
double stepDuration(const KistemakerProtocol& p, std::size_t k);

}  // namespace ehtm
