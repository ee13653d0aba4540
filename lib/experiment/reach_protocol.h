#pragma once
// The reach study's protocol (`ehtm reach`, experiments/arm26/reach.json):
// a read model rests at the first posture; at each switch time the
// controllers switch to the next posture's equilibrium; every free
// coordinate is scored against a minimum-jerk reference of its own (each
// step from one posture to the next over movement_duration_s, starting at
// the switch). The rows are the Kistemaker study's (experiment/
// kistemaker_protocol.h: alpha, lambda, both hybrids, shift or intermittent
// commands), their per-group gains here per muscle. SI units; postures in
// degrees (metres for a translation).

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "experiment/kistemaker_protocol.h"
#include "experiment/minimum_jerk.h"
#include "optimise/model_equilibrium.h"

namespace ehtm {

struct ReachProtocol {
  /// Gravity on in the optimisation; the four paper rows and intermittent lambda.
  ReachProtocol();
  /// The start, then one target per switch; each names every free coordinate.
  std::vector<NamedPosture> postures;
  std::vector<double> switch_times_s{0.0, 1.5};
  double end_time_s{3.0};
  double dt_out_s{0.001};
  double kp{kDefaultKp};
  double kd_s{kDefaultKd_s};
  double delay_s{0.0};
  double movement_duration_s{0.4};  ///< of each reference step
  double lambda_shift_duration_s{0.0};
  double settling_band_deg{2.0};
  double score_dt_s{0.001};
  SearchOptions optimisation{};  ///< gravity on unless the file says otherwise
  IntegratorSettings integrator{};
  std::vector<ControllerRow> controllers;
};

const FieldTable<ReachProtocol>& reachProtocolTable();
std::string reachProtocolFormatMarkdown();

/// InputError naming the file and the field: switch times not increasing,
/// one fewer than the postures, past the end; rows that do not fit.
ReachProtocol reachProtocolFromJson(const nlohmann::json& j, const std::string& context);
ReachProtocol readReachProtocol(const std::string& path);

/// The time from switch k to the next switch or the end [s].
double reachStepDuration(const ReachProtocol& p, std::size_t k);

/// Coordinate `name`'s reference: minimum-jerk steps between its values in
/// the postures.
MinimumJerkTrajectory reachReference(const ReachProtocol& p, const std::string& name);

}  // namespace ehtm
