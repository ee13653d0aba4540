#pragma once
// A muscle path through fixed points on the upper arm (ground-fixed) and the
// forearm:
//   l_MTU = offset + sum_i |p_{i+1} - p_i|,   v_MTU = sum_i u_i . (v_{i+1} - v_i),
// and a tension T gives each point T (u_i - u_{i-1}). Segments between two
// points on one body have constant length (summed once, with the offset) and
// their force pairs cancel on that body, so only the segments that cross the
// elbow are evaluated: +T u at their proximal end, -T u at their distal end.
// With a wrapping cylinder on the upper arm (which is Ground), the crossing
// segment is the geodesic over it (cylinder_wrap.h): its length changes at
// rate u_end . v_end - u_start . v_start, and the tension acts along u_start
// and u_end at the two ends; the contact force on the cylinder goes to
// Ground. Each body's transform is read once per evaluation: every station
// and force follows from it (Simbody's per-station queries cost a cache
// lookup each).

#include <Simbody.h>

#include <vector>

#include <optional>

#include "arm/arm_model.h"
#include "arm/cylinder_wrap.h"
#include "sim/muscle_path.h"

namespace ehtm {

class ViaPointPath : public MusclePath {
 public:
  ViaPointPath(const SimTK::MobilizedBody& upper_arm, const SimTK::MobilizedBody& forearm,
               const std::vector<PathPoint>& points, double offset_m,
               const std::optional<CylinderSpec>& wrap = std::nullopt);

  PathGeometry geometry(const SimTK::State& s) const override;
  double speed(const SimTK::State& s, const PathGeometry& g) const override;

 private:
  struct CrossingSegment {
    const SimTK::MobilizedBody* from;
    SimTK::Vec3 p_from;  ///< station on `from` [m]
    const SimTK::MobilizedBody* to;
    SimTK::Vec3 p_to;
    // Whether an end is on Ground, decided once: MobilizedBody::isGround()
    // costs a dynamic cast, and Ground's transform is the identity.
    bool from_ground, to_ground;
    std::optional<WrapEnd> fixed_from;  ///< a wrapped segment's Ground start
  };
  const SimTK::MobilizedBody* upper_arm_;
  const SimTK::MobilizedBody* forearm_;
  SimTK::MobilizedBodyIndex forearm_index_;
  std::vector<CrossingSegment> crossings_;
  std::optional<WrapCylinder> wrap_;  ///< in Ground (the upper-arm frame)
  double constant_length_m_{0.0};
};

}  // namespace ehtm
