#pragma once
// The EHTM as a Simbody force element with its own continuous state.
//
// States (allocated with allocateZ): z0 = l_CE / l_CEopt (scaled so that the
// integrator's error control sees a quantity of order 1), and, unless the
// activation is constant, z1 = the activation state (q for Zajac, gamma for
// Hatze). Once per realization, in calcForce (Stage::Dynamics, after the
// matter subsystem's Velocity stage), the element
//   1. asks its path for l_MTU and v_MTU,
//   2. asks its stimulation source for STIM,
//   3. evaluates the activity q and the contraction dynamics (lib/muscle),
//   4. stores everything in a Dynamics-stage cache entry (outputs()),
//   5. writes dz0/dt = v_CE / l_CEopt and dz1/dt from the activation dynamics,
//   6. applies F_MTU along the path.

#include <Simbody.h>

#include <memory>
#include <string>

#include "muscle/contraction_dynamics.h"
#include "muscle/muscle_model.h"
#include "sim/muscle_path.h"
#include "sim/stimulation_source.h"

namespace ehtm {

struct MuscleOutputs {
  double stim{};              ///< STIM [-]
  double activation_state{};  ///< q (Zajac) or gamma (Hatze); q for constant
  double q{};                 ///< activity [-]
  double l_CE{};              ///< [m]
  double l_MTU{};             ///< [m]
  double v_MTU{};             ///< [m/s]
  ContractionResult forces{};  ///< v_CE and the element forces
};

class EhtmMuscleForce : public SimTK::Force::Custom::Implementation {
 public:
  /// Adds itself to `forces` (which owns it) and returns a handle that stays
  /// valid as long as the system.
  static const EhtmMuscleForce& add(SimTK::GeneralForceSubsystem& forces, std::string name,
                                    MuscleModel muscle, std::unique_ptr<MusclePath> path,
                                    std::unique_ptr<StimulationSource> stimulation);

  const std::string& name() const { return name_; }
  const MuscleModel& muscle() const { return muscle_; }
  const MusclePath& path() const { return *path_; }

  /// All muscle quantities at the state; needs Stage::Dynamics.
  const MuscleOutputs& outputs(const SimTK::State& s) const;

  double fibreLength(const SimTK::State& s) const;
  void setFibreLength(SimTK::State& s, double l_CE) const;
  double activationState(const SimTK::State& s) const;
  void setActivationState(SimTK::State& s, double value) const;

  /// Puts the fibre in force equilibrium (v_CE = v_MTU = 0) at the path's
  /// current length and the state's activation. Needs Stage::Position.
  /// std::runtime_error naming the muscle if the MTU is slack.
  void equilibrateFibre(SimTK::State& s) const;

  // Force::Custom::Implementation
  void realizeTopology(SimTK::State& s) const override;
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& particle_forces,
                 SimTK::Vector& mobility_forces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  EhtmMuscleForce(const SimTK::GeneralForceSubsystem& forces, std::string name,
                  MuscleModel muscle, std::unique_ptr<MusclePath> path,
                  std::unique_ptr<StimulationSource> stimulation);
  MuscleOutputs evaluate(const SimTK::State& s) const;

  const SimTK::GeneralForceSubsystem& forces_;
  std::string name_;
  MuscleModel muscle_;
  std::unique_ptr<MusclePath> path_;
  std::unique_ptr<StimulationSource> stimulation_;
  bool has_activation_state_;
  mutable SimTK::ZIndex z_;
  mutable SimTK::CacheEntryIndex outputs_index_;
};

}  // namespace ehtm
