#pragma once
// A muscle path through fixed points on the upper arm (ground-fixed) and the
// forearm, on its route (elbow_kinematics.h):
//   l_MTU = offset + sum_i |p_{i+1} - p_i|,   v_MTU = sum_i u_i . (v_{i+1} - v_i),
// and a tension T gives each point T (u_i - u_{i-1}). Segments between two
// points on one body have constant length (the route's constant part) and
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

#include "arm/elbow_kinematics.h"
#include "sim/muscle_path.h"

namespace ehtm {

class ViaPointPath : public MusclePath {
 public:
  ViaPointPath(const SimTK::MobilizedBody& upper_arm, const SimTK::MobilizedBody& forearm,
               ElbowRoute route);

  PathGeometry geometry(const SimTK::State& s) const override;
  double speed(const SimTK::State& s, const PathGeometry& g) const override;

 private:
  const SimTK::MobilizedBody* upper_arm_;
  const SimTK::MobilizedBody* forearm_;
  SimTK::MobilizedBodyIndex forearm_index_;
  ElbowRoute route_;  ///< in Ground (the upper-arm frame)
  // Each crossing's stations [m]; the upper arm's ends are on Ground, whose
  // transform is the identity.
  std::vector<SimTK::Vec3> p_from_, p_to_;
};

}  // namespace ehtm
