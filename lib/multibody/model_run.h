#pragma once
// A run of a read model (model/multibody_model.h) under a ModelProtocol: its
// Simbody system (SimbodyModel) with an EHTM MuscleForce on each muscle's
// ModelPath and the protocol's coordinate loads, started at rest in the
// protocol's posture with every fibre in equilibrium, integrated with the
// protocol's integrator. The model owns no state: each run builds its own
// system and state.
//
// Output rows (modelRunColumns): t [s]; per coordinate <name>_deg and
// <name>_deg_s for a rotation, <name>_m and <name>_m_s for a translation;
// then each muscle's columns (control/muscle_columns.h), prefixed by its
// name.

#include <functional>
#include <string>
#include <vector>

#include "model/multibody_model.h"
#include "multibody/model_protocol.h"
#include "muscle/muscle_parameters.h"
#include "sim/run_simulation.h"

namespace ehtm {

std::vector<std::string> modelRunColumns(const MultibodyModel& model);

/// Runs the protocol, handing each output row to `row`. `muscles` are the
/// model's muscles as EHTMs (model/model_muscles.h), in its order.
/// InputError if a fibre has no equilibrium at the start posture.
SimulationStats runModel(const MultibodyModel& model,
                         const std::vector<MuscleParameters>& muscles,
                         const ModelProtocol& protocol,
                         const std::function<void(const std::vector<double>&)>& row);

/// The same into a CSV file, every row whole also when the run fails, and
/// the coordinates as OpenSim's motion file beside it (common/motion_file.h:
/// run.csv -> run.mot); `also` (if set) sees every row too.
SimulationStats simulateModelCsv(
    const MultibodyModel& model, const std::vector<MuscleParameters>& muscles,
    const ModelProtocol& protocol, const std::string& path,
    const std::function<void(const std::vector<double>&)>& also = {});

}  // namespace ehtm
