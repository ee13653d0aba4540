#pragma once
// The arm model: a ground-fixed upper arm, a forearm+hand on an elbow revolute
// joint, and muscles routed through via points on the two bodies. Read from a
// JSON model file (SI units; degrees only in fields named *_deg), validated
// once. No Simbody here: arm_system.h builds the Simbody system from it.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "common/enum_names.h"
#include "common/field_table.h"
#include "model/wrap_sense.h"
#include "muscle/muscle_parameters.h"

namespace ehtm {

/// The elbow's coordinate as a multibody model and a motion file name it
/// (multibody/elbow_model.h, arm_outputs.h).
inline constexpr const char* kElbowCoordinate = "elbow";

/// The group name that stands for every muscle of a model.
inline constexpr const char* kEveryMuscle = "*";

using Vec3d = std::array<double, 3>;

enum class ArmBody { kUpperArm, kForearm };

struct PathPoint {
  ArmBody body{ArmBody::kUpperArm};
  Vec3d p_m{};  ///< location in the body's frame [m]
  std::string name;
};

/// A wrapping cylinder fixed to the upper arm; the path segment that crosses
/// the elbow wraps over it (cylinder_wrap.h).
struct CylinderSpec {
  Vec3d center_m{};      ///< a point on the axis, upper-arm frame [m]
  Vec3d axis{0, 0, 1};   ///< unit, upper-arm frame
  double radius_m{0.0};  ///< [m]
  WrapSense sense{WrapSense::kShorter};
};

/// How often one muscle path may cross the elbow (each crossing is a segment
/// between the two bodies; a real muscle crosses once).
constexpr int kMaxElbowCrossings = 4;

enum class MuscleFunction { kFlexor, kExtensor };

struct ArmMuscle {
  /// The EHTM (default) or the three-element baseline (muscle/hill3_muscle.h).
  MuscleType type{MuscleType::kEhtm};
  std::string
      id;  ///< the paper's id: BILH, BISH, BRAC, BRAD, TRLO, TRLA, TRME, PRTE, ECRL
  std::string name;
  MuscleFunction function{MuscleFunction::kFlexor};
  std::string group;  ///< optimisation group (BEF, MEE, MEF, or the muscle alone)
  double path_length_offset_m{0.0};  ///< added to the via-point path length [m]
  MuscleParameters params{};
  std::vector<PathPoint> path;                ///< origin, via points, insertion
  std::optional<CylinderSpec> wrap_cylinder;  ///< over the elbow-crossing segment
};

struct ElbowJoint {
  Vec3d location_m{};           ///< joint centre in the upper-arm frame [m]
  Vec3d axis{0.0, 0.0, 1.0};    ///< flexion axis in the upper-arm frame (unit)
  double range_min_rad{0.0};    ///< lower joint limit [rad]
  double range_max_rad{2.618};  ///< upper joint limit [rad]
  double limit_stiffness_N_m_per_rad{200.0};
  double limit_dissipation_s_per_rad{1.0};
  double damping_N_m_s_per_rad{0.0};  ///< passive joint damping
};

struct ForearmSegment {
  double mass_kg{1.0};
  Vec3d com_m{};  ///< centre of mass in the forearm frame [m]
  std::array<Vec3d, 3> inertia_about_com_kg_m2{};  ///< symmetric, positive definite
};

struct ArmModel {
  std::string name;
  std::string source;    ///< where it was read from (a file's path), for messages
  Vec3d gravity_m_s2{};  ///< gravity in the upper-arm frame [m/s^2]
  ElbowJoint elbow{};
  ForearmSegment forearm{};
  std::vector<ArmMuscle> muscles;

  /// Index of the muscle with this id, or -1.
  int muscleIndex(const std::string& id) const;
  /// Indices of the muscles in a group (empty if none).
  /// The muscles of a group, in model order; kEveryMuscle ("*") is the group
  /// of all, wherever a group may be named.
  std::vector<int> groupMembers(const std::string& group) const;
  /// The groups, in order of first appearance.
  std::vector<std::string> groups() const;
};

const EnumNames<MuscleType>& muscleTypeNames();  ///< "ehtm", "hill3"
const EnumNames<WrapSense>& wrapSenseNames();    ///< "shorter", "positive", "negative"

/// The arm model format: the model, its elbow, forearm, muscles, their path
/// points and wrapping cylinders, one table each.
const FieldTable<ArmModel>& armModelTable();
/// Every table of the format, as Markdown.
std::string armModelFormatMarkdown();

/// Reads and validates; InputError names the file and the field.
ArmModel readArmModel(const std::string& path);
/// The same from JSON (a dict from Python); `context` starts every error.
ArmModel armModelFromJson(const nlohmann::json& j, const std::string& context);

}  // namespace ehtm
