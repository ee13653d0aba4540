#pragma once
// A musculoskeletal model as data: bodies, joints, coordinates, wrap objects
// and muscles whose paths run over any bodies. Plain structs, no Simbody;
// readers (model/osim_reader.h) fill them, and a builder makes the Simbody
// system from them. SI units throughout: metres, kilograms, radians (a
// translational coordinate's values in metres), newtons.
//
// Frames: every body has its own frame; "ground" is the body named
// kGroundBody. A joint connects a frame fixed on its parent body to a frame
// fixed on its child body, each given as a body and a transform from that
// body (a translation and body-fixed X-Y-Z rotations, OpenSim's
// convention).

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "model/coordinate_function.h"
#include "model/wrap_sense.h"
#include "muscle/muscle_parameters.h"

namespace ehtm {

using Vec3 = std::array<double, 3>;

inline constexpr const char* kGroundBody = "ground";

/// A frame fixed on a body: p_body = translation + R_xyz(orientation) p_frame.
struct BodyFrame {
  std::string body;
  Vec3 translation_m{0, 0, 0};
  Vec3 orientation_rad{0, 0, 0};  ///< body-fixed rotations about x, then y, then z
};

struct Body {
  std::string name;
  double mass_kg{0};
  Vec3 com_m{0, 0, 0};  ///< centre of mass in the body's frame
  /// Inertia about the centre of mass, in the body's axes: xx yy zz xy xz yz.
  std::array<double, 6> inertia_kg_m2{0, 0, 0, 0, 0, 0};
};

enum class CoordinateKind { kRotational, kTranslational };

struct Coordinate {
  std::string name;
  CoordinateKind kind{CoordinateKind::kRotational};
  double default_value{0};            ///< [rad] or [m]
  double range_min{0}, range_max{0};  ///< [rad] or [m]
  bool locked{false};
  bool clamped{false};  ///< OpenSim's flag: the range is enforced
  /// A soft stop outside the range (Simbody's MobilityLinearStop) and a
  /// viscous damper, [N m/rad], [s/rad] and [N m s/rad] (per metre for a
  /// translation); 0: none. The elbow format sets them; OpenSim keeps its
  /// limit forces apart from the coordinate, and the reader leaves them 0.
  double stop_stiffness{0}, stop_dissipation{0}, damping{0};
};

/// One axis of a custom joint's spatial transform: a rotation about (or a
/// translation along) `axis`, in the parent frame's axes, by
/// function(coordinate). An axis without a coordinate is constant.
struct TransformAxis {
  Vec3 axis{0, 0, 1};
  std::optional<int> coordinate;  ///< index into MultibodyModel::coordinates
  CoordinateFunction function = CoordinateFunction::constant(0.0);
};

enum class JointKind {
  kWeld,    ///< no coordinates
  kPin,     ///< one rotation about the joint frames' common z axis
  kCustom,  ///< three rotations (applied in order) and three translations
};

struct Joint {
  std::string name;
  JointKind kind{JointKind::kWeld};
  BodyFrame parent, child;
  std::vector<int> coordinates;  ///< indices into MultibodyModel::coordinates
  /// kCustom: rotation1..3, then translation1..3 (OpenSim's SpatialTransform).
  std::array<TransformAxis, 6> transform;
};

/// OpenSim's CoordinateCouplerConstraint: dependent = function(independent).
struct CoordinateCoupler {
  std::string name;
  int dependent{0}, independent{0};  ///< indices into MultibodyModel::coordinates
  CoordinateFunction function = CoordinateFunction::linear(1.0, 0.0);
};

enum class WrapKind { kCylinder, kSphere, kEllipsoid };

/// OpenSim's quadrant: the half space (of the wrap object's frame) the path
/// must wrap on; kAll: either side.
enum class WrapQuadrant { kAll, kPlusX, kMinusX, kPlusY, kMinusY, kPlusZ, kMinusZ };

struct WrapObject {
  std::string name;
  WrapKind kind{WrapKind::kCylinder};
  BodyFrame frame;             ///< where it sits on its body
  double radius_m{0};          ///< cylinder and sphere
  double length_m{0};          ///< cylinder, along its z axis
  Vec3 dimensions_m{0, 0, 0};  ///< ellipsoid's semi-axes
  WrapQuadrant quadrant{WrapQuadrant::kAll};
  /// A cylinder without a quadrant: the way round its z axis (the elbow
  /// format's; OpenSim's cylinders go the shorter way).
  WrapSense sense{WrapSense::kShorter};
  bool active{true};
};

enum class PathPointKind {
  kFixed,
  kConditional,  ///< in the path only while its coordinate is inside [range]
  kMoving,       ///< each component a function of a coordinate
};

struct ModelPathPoint {
  std::string name;
  PathPointKind kind{PathPointKind::kFixed};
  std::string body;
  Vec3 location_m{0, 0, 0};  ///< in the body's frame (kFixed, kConditional)
  int coordinate{-1};        ///< kConditional: its coordinate
  double range_min{0}, range_max{0};
  /// kMoving: x, y, z as functions of coordinates (indices in
  /// moving_coordinates).
  std::array<std::optional<CoordinateFunction>, 3> moving;
  std::array<int, 3> moving_coordinates{-1, -1, -1};
};

/// A wrap object on a muscle's path, over the points [range_begin,
/// range_end] (1-based, OpenSim's; -1 -1: the whole path).
struct PathWrap {
  int wrap_object{0};  ///< index into MultibodyModel::wrap_objects
  int range_begin{-1}, range_end{-1};
};

/// What a muscle was in its source model: the class, and the fields the
/// EHTM does not take (kept to say what the mapping lost).
struct MuscleSource {
  std::string class_name;
  double pennation_at_optimal_rad{0};
};

struct ModelMuscle {
  std::string name;
  MuscleType type{MuscleType::kEhtm};  ///< the elbow format's; OpenSim's: EHTMs
  double F_max_N{0};
  double l_CEopt_m{0};
  double l_SEE0_m{0};
  MuscleSource source;
  std::vector<ModelPathPoint> points;
  std::vector<PathWrap> wraps;
  double path_length_offset_m{0};  ///< added to the path's length (the elbow format's)
};

struct MultibodyModel {
  std::string name;
  std::string source;  ///< the file it was read from
  Vec3 gravity_m_s2{0, -9.80665, 0};
  std::vector<Body> bodies;  ///< without ground
  std::vector<Joint> joints;
  std::vector<Coordinate> coordinates;
  std::vector<CoordinateCoupler> couplers;
  std::vector<WrapObject> wrap_objects;
  std::vector<ModelMuscle> muscles;

  /// Index of a coordinate by name, or -1.
  int coordinateIndex(const std::string& name) const;
  /// Index of a body by name, or -1 (ground is not a body of the list).
  int bodyIndex(const std::string& name) const;
  /// Index of a muscle by name, or -1.
  int muscleIndex(const std::string& name) const;
};

/// The coordinates a posture sets: neither locked nor a coupler's dependent
/// (indices, ascending).
std::vector<int> freeCoordinates(const MultibodyModel& model);

}  // namespace ehtm
