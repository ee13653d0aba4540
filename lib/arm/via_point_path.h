#pragma once
// A muscle path through fixed points on the upper arm (ground-fixed) and the
// forearm:
//   l_MTU = offset + sum_i |p_{i+1} - p_i|,   v_MTU = sum_i u_i . (v_{i+1} - v_i),
// and a tension T gives each point T (u_i - u_{i-1}). Segments between two
// points on one body have constant length (summed once, with the offset) and
// their force pairs cancel on that body, so only the segments that cross the
// elbow are evaluated: +T u at their proximal end, -T u at their distal end.

#include <Simbody.h>

#include <vector>

#include "arm/arm_model.h"
#include "sim/muscle_path.h"

namespace ehtm {

class ViaPointPath : public MusclePath {
 public:
  ViaPointPath(const SimTK::MobilizedBody& upper_arm, const SimTK::MobilizedBody& forearm,
               const std::vector<PathPoint>& points, double offset_m);

  PathKinematics kinematics(const SimTK::State& s) const override;
  double length(const SimTK::State& s) const override;
  void applyTension(const SimTK::State& s, double tension,
                    SimTK::Vector_<SimTK::SpatialVec>& body_forces) const override;

 private:
  struct CrossingSegment {
    const SimTK::MobilizedBody* from;
    SimTK::Vec3 p_from;  ///< station on `from` [m]
    const SimTK::MobilizedBody* to;
    SimTK::Vec3 p_to;
  };
  std::vector<CrossingSegment> crossings_;
  double constant_length_m_{0.0};
};

}  // namespace ehtm
