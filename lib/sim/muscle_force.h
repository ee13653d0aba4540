#pragma once
// A muscle as a Simbody force element: the EHTM (four elements) or the
// three-element Hill baseline, selected by MuscleType, with its own continuous state and
// its own controller (the paper's central idea: the controller lives inside the muscle,
// with direct access to the muscle's own state).
//
// States (allocated with allocateZ): z0 = l_CE / l_CEopt (scaled so that the
// integrator's error control sees a quantity of order 1), and, unless the
// activation is constant, z1 = the activation state (q for Zajac, gamma for
// Hatze). A controller that reads delayed signals keeps a MuscleHistory in an
// auto-update discrete variable: its update (the history plus the sample at
// the current time) is computed at every realization to Acceleration and
// swapped in by the integrator only after an accepted step, so the delay line
// holds the trajectory and never a trial stage.
//
// Once per realization, in calcForce (Stage::Dynamics, after the matter
// subsystem's Velocity stage), the element
//   1. asks its path for l_MTU and v_MTU,
//   2. evaluates the muscle and its controller (evaluateMuscle,
//      control/controlled_muscle.h: the activity q, the contraction
//      dynamics, STIM from the schedules, its history and its current l_CE,
//      v_CE, and the states' derivatives),
//   3. stores everything in a Dynamics-stage cache entry (outputs()),
//   4. writes dz0/dt = v_CE / l_CEopt and dz1/dt,
//   5. applies F_MTU along the path.

#include <Simbody.h>

#include <memory>
#include <string>
#include <vector>

#include "control/controlled_muscle.h"
#include "control/controller.h"
#include "muscle/contraction_dynamics.h"
#include "muscle/muscle_model.h"
#include "sim/muscle_path.h"
#include "sim/schedule_clock.h"

namespace ehtm {

/// A muscle's evaluation (control/controlled_muscle.h) with the path's
/// geometry, for applying F_MTU.
struct MuscleOutputs : MuscleEvaluation {
  PathGeometry path{};
};

class MuscleForce : public SimTK::Force::Custom::Implementation {
 public:
  /// Adds itself to `forces` (which owns it) and returns a handle that stays
  /// valid as long as the system. Validates the controller (InputError naming
  /// the muscle) and registers its breakpoints with the clock.
  static const MuscleForce& add(SimTK::GeneralForceSubsystem& forces, std::string name,
                                MuscleModel muscle, std::unique_ptr<MusclePath> path,
                                ControllerParameters controller, ScheduleClock& clock,
                                MuscleType type = MuscleType::kEhtm);

  const std::string& name() const { return name_; }
  const MuscleModel& muscle() const { return muscle_; }
  const MusclePath& path() const { return *path_; }
  const ControllerParameters& controller() const { return controller_; }

  /// All muscle quantities at the state; needs Stage::Dynamics.
  const MuscleOutputs& outputs(const SimTK::State& s) const;

  /// The fibre length: a state of the EHTM; l_MTU - l_SEE0 for the
  /// three-element muscle (needs Stage::Position).
  double fibreLength(const SimTK::State& s) const;
  void setFibreLength(SimTK::State& s, double l_CE) const;  ///< EHTM only
  MuscleType type() const { return type_; }
  /// This muscle's own states (fibre, activation) as indices into the
  /// system's y (for the Rosenbrock-W method's matrix: they change only this
  /// muscle's derivatives and the forearm's).
  std::vector<int> stateIndices(const SimTK::State& s) const;
  double activationState(const SimTK::State& s) const;
  void setActivationState(SimTK::State& s, double value) const;

  /// Puts the fibre in force equilibrium (v_CE = v_MTU = 0) at the path's
  /// current length and the state's activation, and starts the history with
  /// that sample. Needs Stage::Position. InputError naming the muscle if the
  /// MTU is slack (no force equilibrium exists).
  void equilibrateFibre(SimTK::State& s) const;

  /// Copies the controller's history from one state to another (for states
  /// made between steps, such as interpolated output states).
  void copyHistory(const SimTK::State& from, SimTK::State& to) const;
  /// The history in a state (empty if the controller keeps none).
  const MuscleHistory& history(const SimTK::State& s) const;
  /// The history to record an accepted step's sample in (a run that steps
  /// without realizing: arm/arm_dynamics.h); invalidates the Dynamics stage.
  /// Needs a controller that keeps a history (needsHistory).
  MuscleHistory& updHistory(SimTK::State& s) const;
  /// Whether the controller keeps a history (needsHistory).
  bool keepsHistory() const { return has_history_; }

  // Force::Custom::Implementation
  void realizeTopology(SimTK::State& s) const override;
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& particle_forces,
                 SimTK::Vector& mobility_forces) const override;
  void realizeAcceleration(const SimTK::State& s) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  MuscleForce(const SimTK::GeneralForceSubsystem& forces, std::string name,
              MuscleModel muscle, std::unique_ptr<MusclePath> path,
              ControllerParameters controller, const ScheduleClock& clock,
              MuscleType type);
  MuscleOutputs evaluate(const SimTK::State& s) const;

  const SimTK::GeneralForceSubsystem& forces_;
  std::string name_;
  MuscleModel muscle_;
  std::unique_ptr<MusclePath> path_;
  ControllerParameters controller_;
  const ScheduleClock& clock_;
  MuscleType type_;
  bool has_activation_state_;
  int activation_offset_;  ///< index of the activation state among this muscle's z
  bool has_history_;
  MuscleHistory empty_history_;
  mutable SimTK::ZIndex z_;
  mutable SimTK::CacheEntryIndex outputs_index_;
  mutable SimTK::DiscreteVariableIndex history_index_;
};

}  // namespace ehtm
