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
//   2. evaluates the activity q and the contraction dynamics (lib/muscle),
//   3. asks its controller for STIM (lib/control), from the schedules, its
//      history and its current l_CE, v_CE,
//   4. stores everything in a Dynamics-stage cache entry (outputs()),
//   5. writes dz0/dt = v_CE / l_CEopt and dz1/dt from the activation dynamics,
//   6. applies F_MTU along the path.

#include <Simbody.h>

#include <memory>
#include <string>
#include <vector>

#include "control/controller.h"
#include "muscle/contraction_dynamics.h"
#include "muscle/muscle_model.h"
#include "sim/muscle_path.h"
#include "sim/schedule_clock.h"

namespace ehtm {

struct MuscleOutputs {
  StimulationParts stim{};    ///< each source and the total STIM [-]
  double activation_state{};  ///< q (Zajac) or gamma (Hatze); q for constant
  double q{};                 ///< activity [-]
  double l_CE{};              ///< [m]
  double l_MTU{};             ///< [m]
  double v_MTU{};             ///< [m/s]
  /// v_CE and the element forces; the three-element muscle has no SEE or SDE
  /// (both 0) and reports its parallel damper below.
  ContractionResult forces{};
  double F_parallel_damping{};  ///< three-element muscle only [N]
  PathGeometry path{};          ///< the path's geometry, for applying F_MTU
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
  /// The delay line's sample of the outputs (l_CE, v_CE, tendon force).
  FibreSample sampleOf(double t, const MuscleOutputs& o) const;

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
