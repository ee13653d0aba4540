#pragma once
// The Simbody system of a MultibodyModel (model/multibody_model.h): one
// mobilized body per joint, in tree order from the ground. A weld joint is a
// MobilizedBody::Weld, a pin joint a Pin (about the joint frames' z axis), a
// custom joint that only turns by its one coordinate about one axis (the
// other rotations zero, the translations constant) a Pin about that axis,
// any other custom joint a FunctionBased mobilizer whose six functions (rotations 1-3,
// then translations 1-3, about and along the joint's axes) are the model's
// CoordinateFunctions, with as many mobilities as coordinates. A coupler is
// a Constraint::CoordinateCoupler, a locked coordinate a
// Constraint::ConstantCoordinate at its default value; a coordinate's stop
// a Force::MobilityLinearStop, its damping a MobilityLinearDamper. Gravity is a
// Force::Gravity. The muscles are not part of it: they are forces added by
// whoever runs the model.
//
// Model apart from state: the system is built once (forces such as the
// muscles may be added to forces() until the first defaultState()); each
// run makes its own State from defaultState().

#include <Simbody.h>

#include <memory>
#include <string>
#include <vector>

#include "model/multibody_model.h"

namespace ehtm {

/// A BodyFrame as the transform from its body: OpenSim's translation and
/// body-fixed X-Y-Z rotations.
SimTK::Transform frameTransform(const BodyFrame& f);

class SimbodyModel {
 public:
  /// InputError (naming model.source) for a model that is not a tree from
  /// the ground: a body without a joint, two joints to one body, a loop.
  explicit SimbodyModel(const MultibodyModel& model);
  SimbodyModel(const SimbodyModel&) = delete;
  SimbodyModel& operator=(const SimbodyModel&) = delete;

  const MultibodyModel& model() const { return model_; }
  SimTK::MultibodySystem& system() { return system_; }
  const SimTK::MultibodySystem& system() const { return system_; }
  const SimTK::SimbodyMatterSubsystem& matter() const { return matter_; }
  SimTK::GeneralForceSubsystem& forces() { return forces_; }

  /// The state at the coordinates' defaults, at rest, with the couplers
  /// satisfied (assembled to 1e-12), realized to Stage::Position.
  SimTK::State defaultState() const;

  /// A coordinate's value [rad or m] and speed, and setting them.
  double coordinate(const SimTK::State& s, int c) const;
  double speed(const SimTK::State& s, int c) const;
  void setCoordinate(SimTK::State& s, int c, double value) const;
  void setSpeed(SimTK::State& s, int c, double value) const;
  /// Every coordinate to `posture` [rad or m, per model coordinate], then
  /// each coupler's dependent to where its function of the independent puts
  /// it (in the couplers' order); not realized.
  void setPosture(SimTK::State& s, const std::vector<double>& posture) const;

  /// The system's u index of coordinate c (its speed).
  int uIndex(const SimTK::State& s, int c) const;
  /// Adds a generalized force on coordinate c [N m or N] to `mobility_forces`.
  void addCoordinateForce(const SimTK::State& s, int c, double force,
                          SimTK::Vector& mobility_forces) const;

  /// The mobilized body of a model body, or of kGroundBody.
  const SimTK::MobilizedBody& body(const std::string& name) const;

 private:
  struct CoordinateSlot {
    SimTK::MobilizedBodyIndex mobod;
    SimTK::MobilizerQIndex q;
  };

  MultibodyModel model_;
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  std::vector<SimTK::MobilizedBodyIndex> body_index_;  ///< per model body
  std::vector<CoordinateSlot> slots_;                  ///< per model coordinate
};

}  // namespace ehtm
