#pragma once
// The protocol file of `ehtm simulate` (JSON, SI units; degrees only in
// fields named *_deg):
//   start_angle_deg     elbow flexion at t = 0 (inside the model's range)
//   duration_s, dt_out_s
//   integrator          {"name": rk_merson | rk3 | rk_feldberg | cpodes |
//                        semi_explicit_euler2 | explicit_euler,
//                        "accuracy", "max_step_s", "fixed_step_s"}
//   hold_until_s        the elbow is locked until then (settling), default 0
//   gravity             true (default) or false
//   initial_activation  "rest" (default: q0 / gamma = 0) or "steady" (the
//                        activation each muscle's STIM(0) settles to)
//   stimulation         {"<muscle id or group>": number | "t:v,..."}, values
//                        in [0, 1]: an open-loop (alpha) controller; muscles
//                        not named get STIM 0; a muscle id overrides its group
//   controllers         {"<muscle id or group>": {"type": alpha | lambda |
//                        hybrid_kistemaker | hybrid_standard | reflex,
//                        "stim_open", "lambda_m" [m], "kp" [-], "kd_s" [s],
//                        "delay_s" [s], "feedback_only_when_stretched",
//                        "omega" [-], "t_contr_s" [s], "tau_s" [s],
//                        "reflex_hold_while_stretched", "external"}}
//                        (control/controller.h); schedules are numbers or
//                        "t:v,..." strings; a muscle may not appear in both
//                        stimulation and controllers
//   loads               [{"type": "elbow_torque", "schedule": "t:N m,..."},
//                        {"type": "forearm_force", "point_m": [x,y,z] (forearm
//                         frame), "direction": [x,y,z] (upper-arm frame),
//                         "schedule": "t:N,..."}]

#include <string>

#include "arm/arm_model.h"
#include "arm/arm_system.h"
#include "nlohmann/json_fwd.hpp"
#include "sim/integrator_settings.h"

namespace ehtm {

enum class InitialActivation { kRest, kSteady };

struct ArmProtocol {
  double start_angle_rad{M_PI / 2};
  double duration_s{1.0};
  double dt_out_s{0.001};
  IntegratorSettings integrator{};
  InitialActivation initial_activation{InitialActivation::kRest};
  ArmSetup setup{};  ///< stimulation per muscle of the model, loads, gravity, hold
};

/// Reads a protocol for `model`; InputError names the file and the field (an
/// unknown muscle or group, a value out of range, a start angle outside the
/// joint range).
ArmProtocol readArmProtocol(const std::string& path, const ArmModel& model);
ArmProtocol armProtocolFromJson(const nlohmann::json& j, const ArmModel& model,
                                const std::string& context);

/// The activation states the protocol starts from, one per muscle ("steady":
/// the state that STIM_open(0) + external(0) settles to).
std::vector<double> initialActivationStates(const ArmModel& model,
                                            const ArmProtocol& protocol);

}  // namespace ehtm
