#pragma once
// The equilibrium-point file (eps.json): for each target elbow angle, or
// each posture of a read model (a value per free coordinate), the
// stimulation that holds it (per group and per muscle), the lambda targets
// (each muscle's equilibrium fibre length, Eq. 14), and what a simulation
// achieved with them. SI units; angles in degrees where the name says deg
// (a posture's translations in metres). An elbow file has target_deg and
// no postures; a model's file has posture_deg and no target_deg.

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "arm/arm_model.h"
#include "model/multibody_model.h"

namespace ehtm {

struct EquilibriumPoint {
  double target_deg{};  ///< the elbow's (a model's point: 0, not written)
  std::map<std::string, double> posture_deg;           ///< a model's: per free coordinate
  std::map<std::string, double> group_stimulation;     ///< per optimisation group [-]
  std::map<std::string, double> stimulation;           ///< per muscle id [-]
  std::map<std::string, double> lambda_m;              ///< per muscle id [m]
  double achieved_angle_deg{};                         ///< simulated, at t1
  double achieved_speed_deg_s{};                       ///< simulated, at t1
  std::map<std::string, double> achieved_posture_deg;  ///< a model's, at t1
  double disturbance_displacement_deg{};               ///< simulated, after t1 (Eq. 13)
  double static_stiffness_N_m_per_rad{};               ///< -d torque / d angle at rest
};

struct EquilibriumSet {
  std::string model;
  std::string criterion;  ///< "stiffness", "effort" or "transfer"
  unsigned seed{0};
  double t1_s{1.0};
  bool gravity{false};
  /// The tolerances of Eqs. 10, 11 the points were verified to (a model's
  /// file states them; NaN: not stated).
  double eps_angle_deg{NAN}, eps_speed_deg_s{NAN};
  std::vector<EquilibriumPoint> equilibria;

  /// Whether the points are a model's postures (not elbow angles).
  bool postures() const {
    return !equilibria.empty() && !equilibria.front().posture_deg.empty();
  }
};

/// The format's documentation (its field tables as Markdown).
std::string epsFormatMarkdown();
/// Every field, as the file holds it.
nlohmann::json epsToJson(const EquilibriumSet& eps);
/// Written under a temporary name and renamed when complete.
void writeEpsFile(const EquilibriumSet& eps, const std::string& path);
/// InputError naming the file and field; checks the ids and the angles
/// against `model`.
EquilibriumSet readEpsFile(const std::string& path, const ArmModel& model);
EquilibriumSet epsFromJson(const nlohmann::json& j, const ArmModel& model,
                           const std::string& context);

/// A read model's file: every point names each free coordinate of `model`
/// inside its range, and a stimulation and lambda for each of its muscles.
EquilibriumSet readEpsFile(const std::string& path, const MultibodyModel& model);
EquilibriumSet epsFromJson(const nlohmann::json& j, const MultibodyModel& model,
                           const std::string& context);

/// The per-muscle vector of a per-id map, in the model's order (InputError if
/// an id is missing).
std::vector<double> perMuscle(const std::map<std::string, double>& values,
                              const ArmModel& model, const std::string& context);

}  // namespace ehtm
