#pragma once
// OpenSim models (.osim) read into a MultibodyModel, with Simbody's own XML
// reader (SimTK::Xml). Both the 4.x format (joints in the model's JointSet,
// frames as PhysicalOffsetFrames and sockets) and the 3.x format (each
// body's joint inside it, parent_body and location_in_parent). Elements are
// matched by tag, never by their name attribute.
//
// What is read: bodies; WeldJoint, PinJoint and CustomJoint (SpatialTransform
// with Constant, LinearFunction, PiecewiseLinearFunction, NaturalCubicSpline,
// SimmSpline and MultiplierFunction); coordinates (default, range, locked,
// clamped); CoordinateCouplerConstraint; WrapCylinder, WrapSphere and
// WrapEllipsoid; and every muscle class that has max_isometric_force,
// optimal_fiber_length, tendon_slack_length and pennation_angle_at_optimal,
// with its GeometryPath (PathPoint, ConditionalPathPoint, MovingPathPoint,
// PathWrap). What cannot be modelled (another joint, constraint or force
// class, a contact force, WrapTorus, a muscle without those fields, a frame
// on another frame, units other than metres and newtons) is an InputError
// naming the file, the element's tag, its name and where it sits. What does
// not change the dynamics (geometry, markers, controllers, probes, contact
// geometry without forces) is skipped and listed in `ignored`.

#include <string>
#include <vector>

#include "common/enum_names.h"
#include "model/multibody_model.h"

namespace ehtm {

struct OsimModel {
  MultibodyModel model;
  /// What was skipped, one entry per kind: "MarkerSet (3 objects)", ...
  std::vector<std::string> ignored;
  /// What was changed to be physical, one entry each: a diagonal inertia
  /// whose moments break the triangle inequality (OpenSim's planar models
  /// give 0 0 I_zz) has its smaller moments raised to half the largest,
  /// which leaves rotation about the largest moment's axis as it was.
  std::vector<std::string> adjusted;
};

/// OpenSim's element tags of the joints and wrap objects it reads.
const EnumNames<JointKind>& osimJointTags();
const EnumNames<WrapKind>& osimWrapTags();

/// Reads `path` (at most kMaxInputFileBytes); InputError as the header says.
OsimModel readOsim(const std::string& path);
/// The same from text; `context` names it in errors.
OsimModel parseOsim(const std::string& text, const std::string& context);

}  // namespace ehtm
