#pragma once
// Equilibrium points of a read model (model/multibody_model.h) over postures:
// the paper's section 2.4 on several coordinates. As for the elbow
// (optimise/equilibrium_search.h), in two stages:
//  1. static pre-solve (StaticModel): the muscles' stimulations u in [0, 1]
//     such that the generalized force on every free coordinate balances at
//     the posture with every fibre in force equilibrium at its steady
//     activation (one equality constraint per free coordinate), minimising
//     effort (the sum of the stimulations, Eq. 12) or maximising the
//     stiffness (Eq. 13) in the weakest direction: the smallest eigenvalue
//     of the symmetric part of K = -dF/dq (a constant unit load's largest
//     displacement, to first order, is its inverse). NLopt's COBYLA from a
//     fixed start and `starts` seeded random ones.
//  2. verification by simulation (open-loop alpha control): released at rest
//     at the posture with the steady activations, every free coordinate must
//     be within eps_angle_deg of its target and slower than eps_speed_deg_s
//     at t1 (Eqs. 10, 11, degrees for rotations, metres for translations);
//     then `disturbance_size` N m (N) acts on every free coordinate from t1,
//     and the largest displacement after its duration is recorded.
// Each muscle is its own optimisation group (fixed_groups names muscles).
// Postures run in parallel, one Simbody system per thread; posture i's
// random starts come from seed + i, whatever the thread count.

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "model/multibody_model.h"
#include "muscle/muscle_parameters.h"
#include "optimise/equilibrium_search.h"

namespace ehtm {

/// A posture as a file names it: a value per free coordinate, by name,
/// degrees for a rotation, metres for a translation.
using NamedPosture = std::map<std::string, double>;

/// Every model coordinate's value [rad or m]: the named free ones, the
/// locked ones at their value, the dependents at their default (a run puts
/// them where their couplers do). InputError naming `context`, the
/// coordinate and its range: a free coordinate left out, a value outside
/// its range, a coordinate that is not free or not in the model.
std::vector<double> modelPosture(const MultibodyModel& model, const NamedPosture& p,
                                 const std::string& context);

/// A JSON list of min_size to kMaxEquilibriumPostures postures, each an
/// object of numbers by coordinate name (not yet checked against a model).
/// InputError naming `context` and the entry.
std::vector<NamedPosture> postureListFromJson(const nlohmann::json& j,
                                              const std::string& context,
                                              std::size_t min_size = 1);

/// POSTURES.json: a non-empty JSON list of postures (at most kMaxPostures),
/// [{"r_shoulder_elev": 30, "r_elbow_flex": 90}, ...]. InputError naming the
/// file, the entry and the coordinate.
std::vector<NamedPosture> readPostureList(const std::string& path,
                                          const MultibodyModel& model);
inline constexpr std::size_t kMaxEquilibriumPostures = 1000;

/// InputError for settings out of range, a posture as modelPosture says, a
/// fixed group that is not a muscle, or the hand-force disturbance (the
/// elbow's); SimulationError if no start reaches the balance at a posture.
SearchReport findModelEquilibria(const MultibodyModel& model,
                                 const std::vector<MuscleParameters>& muscles,
                                 const std::vector<NamedPosture>& postures,
                                 const SearchOptions& options,
                                 const std::string& context = "postures");

/// Stage 2 for one point (its posture_deg and stimulation): fills the
/// achieved posture, the largest speed and the disturbance displacement;
/// whether Eqs. 10 and 11 hold on every free coordinate.
bool verifyModelEquilibrium(const MultibodyModel& model,
                            const std::vector<MuscleParameters>& muscles,
                            const SearchOptions& options, EquilibriumPoint* p);

}  // namespace ehtm
