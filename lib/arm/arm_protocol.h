#pragma once
// The protocol file of `ehtm simulate` (JSON, SI units; degrees only in
// fields named *_deg). Its fields, their units, defaults and ranges are
// declared once, in the table of arm_protocol.cpp (`ehtm formats` prints it,
// and docs/formats.md is that output): the start angle, duration
// and output interval, the integrator block (sim/integrator_settings.h), a
// hold, gravity, the initial activation, open-loop stimulations and
// controllers (control/controller.h) per muscle or group, and external loads.

#include <string>

#include "arm/arm_model.h"
#include "arm/arm_system.h"
#include "common/enum_names.h"
#include "nlohmann/json_fwd.hpp"
#include "sim/integrator_settings.h"

namespace ehtm {

enum class InitialActivation { kRest, kSteady };
/// "rest", "steady".
const EnumNames<InitialActivation>& initialActivationNames();

struct ArmProtocol {
  double start_angle_rad{M_PI / 2};
  double duration_s{1.0};
  double dt_out_s{0.001};
  IntegratorSettings integrator{};
  InitialActivation initial_activation{InitialActivation::kRest};
  ArmSetup setup{};  ///< stimulation per muscle of the model, loads, gravity, hold
};

/// The protocol format's documentation (the protocol, its loads; the
/// controller and integrator blocks have their own tables).
std::string armProtocolFormatMarkdown();

/// Reads a protocol for `model`; InputError names the file and the field (an
/// unknown muscle or group, a value out of range, a start angle outside the
/// joint range).
ArmProtocol readArmProtocol(const std::string& path, const ArmModel& model);
ArmProtocol armProtocolFromJson(const nlohmann::json& j, const ArmModel& model,
                                const std::string& context);

/// A muscle's activation state at t = 0: at rest, or ("steady") what
/// STIM_open(0) + external(0) of its controller settles to.
double initialActivationState(const ActivationParameters& a,
                              const ControllerParameters& c, InitialActivation initial);

/// The activation states the protocol starts from, one per muscle ("steady":
/// the state that STIM_open(0) + external(0) settles to).
std::vector<double> initialActivationStates(const ArmModel& model,
                                            const ArmProtocol& protocol);

}  // namespace ehtm
