#pragma once
// The protocol of `ehtm simulate --model MODEL.osim` (JSON, SI units;
// degrees only in fields named *_deg): the start posture per coordinate,
// duration and output interval, the integrator block, gravity, the initial
// activation, open-loop stimulations and controllers per muscle (or "all"),
// and loads on coordinates. Its fields are declared once, in the table of
// model_protocol.cpp (`ehtm formats` prints it). No Simbody here.

#include <string>
#include <vector>

#include "arm/arm_protocol.h"  // InitialActivation
#include "common/piecewise_linear.h"
#include "control/controller.h"
#include "model/multibody_model.h"
#include "nlohmann/json_fwd.hpp"
#include "sim/integrator_settings.h"

namespace ehtm {

/// A generalized force on one coordinate over time: N m on a rotation, N on
/// a translation.
struct CoordinateLoad {
  int coordinate{0};  ///< index into the model's coordinates
  PiecewiseLinear schedule = PiecewiseLinear::constant(0.0);
};

struct ModelProtocol {
  std::vector<double> start_posture;  ///< per coordinate [rad or m]
  double duration_s{1.0};
  double dt_out_s{0.001};
  IntegratorSettings integrator{};
  bool gravity{true};
  InitialActivation initial_activation{InitialActivation::kRest};
  std::vector<ControllerParameters> controllers;  ///< per muscle, in the model's order
  std::vector<CoordinateLoad> loads;
};

/// The format's documentation (the protocol and its loads).
std::string modelProtocolFormatMarkdown();

/// InputError naming `context` and the field: an unknown coordinate or
/// muscle, a start value outside its coordinate's range, a locked
/// coordinate moved, a value out of range.
ModelProtocol modelProtocolFromJson(const nlohmann::json& j, const MultibodyModel& model,
                                    const std::string& context);
ModelProtocol readModelProtocol(const std::string& path, const MultibodyModel& model);

}  // namespace ehtm
