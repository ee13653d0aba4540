// lib/multibody/model_path: a muscle's path on a read model. Its length
// against the closed-form points of the pendulum fixture (a conditional point
// leaving the path, a moving point following its functions); its forces do
// the virtual work of the tension (generalized force = -T dl/dq, by central
// differences, for every coordinate of Arm26 and of the leg, moving points
// and couplers included); its lengthening speed is -r . u and the length's
// time derivative.

#include "multibody/model_path.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "model/osim_reader.h"
#include "test_support.h"

namespace ehtm {
namespace {

MultibodyModel readModel(const std::string& relative) {
  return readOsim(test::sourcePath(relative)).model;
}

TEST(ModelPath, ThePendulumsLengthIsItsClosedFormPointsDistances) {
  const SimbodyModel m(readModel("tests/data/osim/pendulum_4x.osim"));
  const ModelPath path(m, 0);
  const CoordinateFunction& z = *m.model().muscles[0].points[2].moving[2];
  for (double q : {-0.5, 0.2, 1.0, 1.8}) {
    SimTK::State s = m.defaultState();
    m.setCoordinate(s, 0, q);
    m.system().realize(s, SimTK::Stage::Position);
    const SimTK::Transform X_GB =
        SimTK::Transform(SimTK::Rotation(0.2, SimTK::ZAxis), SimTK::Vec3(0, 1, 0)) *
        SimTK::Transform(SimTK::Rotation(q, SimTK::ZAxis),
                         SimTK::Vec3((q + 1) * (q + 1) / 1000, 0.002, 0)) *
        ~SimTK::Transform(SimTK::Vec3(0, 0.05, 0));
    const SimTK::Vec3 origin(0.05, 1.1, 0), via = X_GB * SimTK::Vec3(0.03, -0.1, 0);
    const SimTK::Vec3 insertion =
        X_GB * SimTK::Vec3(2 * (0.01 + (q + 1) * 0.01), -0.3, z.value(q));
    const bool via_active = q >= 0 && q <= 1.5;
    const double expected = via_active ? (via - origin).norm() + (insertion - via).norm()
                                       : (insertion - origin).norm();
    EXPECT_NEAR(path.length(s), expected, 1e-15) << q;
  }
}

// The state with each rotational coordinate at `fraction` of its range.
SimTK::State atFraction(const SimbodyModel& m, double fraction) {
  SimTK::State s = m.defaultState();
  const int n = static_cast<int>(m.model().coordinates.size());
  for (int c = 0; c < n; ++c) {
    const Coordinate& k = m.model().coordinates[static_cast<std::size_t>(c)];
    if (k.kind == CoordinateKind::kRotational && !k.locked)
      m.setCoordinate(s, c, k.range_min + fraction * (k.range_max - k.range_min));
    m.setSpeed(s, c, 0.3 + 0.1 * c);
  }
  m.system().realize(s, SimTK::Stage::Velocity);
  return s;
}

TEST(ModelPath, WrapObjectsChangeTheLengthsOfTheMusclesThatNameThem) {
  // Against the same models with their paths' wraps taken out: every muscle
  // with a wrap is longer somewhere in its range, never shorter, and the
  // others are the same.
  for (const char* file :
       {"models/opensim/arm26.osim", "models/opensim/leg6dof9musc.osim"}) {
    MultibodyModel unwrapped = readModel(file);
    for (ModelMuscle& muscle : unwrapped.muscles) muscle.wraps.clear();
    const SimbodyModel m(readModel(file)), straight(unwrapped);
    int wrapped_muscles = 0;
    for (std::size_t i = 0; i < m.model().muscles.size(); ++i) {
      SCOPED_TRACE(std::string(file) + " " + m.model().muscles[i].name);
      const ModelPath path(m, static_cast<int>(i)), line(straight, static_cast<int>(i));
      double longest_gain = 0;
      for (double f = 0.0; f <= 1.0; f += 0.05) {
        const double gain =
            path.length(atFraction(m, f)) - line.length(atFraction(straight, f));
        EXPECT_GE(gain, -1e-15);
        longest_gain = std::max(longest_gain, gain);
      }
      if (m.model().muscles[i].wraps.empty()) {
        EXPECT_EQ(longest_gain, 0.0);
      } else {
        EXPECT_GT(longest_gain, 1e-4);
        ++wrapped_muscles;
      }
    }
    if (std::string(file).find("arm26") != std::string::npos) {
      EXPECT_EQ(wrapped_muscles, 5);
    }
  }
}

TEST(ModelPath, ItsForcesDoTheTensionsVirtualWorkAndItsSpeedIsTheLengthsRate) {
  for (const char* file :
       {"models/opensim/arm26.osim", "models/opensim/leg6dof9musc.osim"})
    for (double fraction : {0.1, 0.37, 0.63, 0.9}) {
      const SimbodyModel m(readModel(file));
      const SimTK::State s = atFraction(m, fraction);
      const int n = static_cast<int>(m.model().coordinates.size());
      for (std::size_t i = 0; i < m.model().muscles.size(); ++i) {
        SCOPED_TRACE(std::string(file) + " " + m.model().muscles[i].name + " at " +
                     std::to_string(fraction));
        const ModelPath path(m, static_cast<int>(i));
        const SimTK::Vector f = path.unitGeneralizedForces(s, path.geometry(s));
        // An ellipsoid's wrap off its principal planes is not a geodesic; next
        // to another wrap on the same segment (TRIlong: the glenoid cylinder
        // and the humeral head) the two tangencies are then not exactly the
        // length's stationary point (measured at most 0.65 mm over a 31 x 31
        // grid of Arm26's postures; docs/opensim.md).
        const ModelMuscle& muscle = m.model().muscles[i];
        const bool mixed =
            muscle.wraps.size() > 1 &&
            std::any_of(muscle.wraps.begin(), muscle.wraps.end(), [&](const PathWrap& w) {
              return m.model()
                         .wrap_objects[static_cast<std::size_t>(w.wrap_object)]
                         .kind == WrapKind::kEllipsoid;
            });
        const double tolerance = mixed ? 1e-3 : 1e-8;
        double power = 0;
        for (int c = 0; c < n; ++c) {
          const double h = 1e-6;
          SimTK::State t = s;
          m.setCoordinate(t, c, m.coordinate(s, c) + h);
          m.system().realize(t, SimTK::Stage::Position);
          const double up = path.length(t);
          m.setCoordinate(t, c, m.coordinate(s, c) - h);
          m.system().realize(t, SimTK::Stage::Position);
          const double dl_dq = (up - path.length(t)) / (2 * h);
          // Coordinate c's generalized force: f dotted with the speeds of c
          // alone at 1 (its u is its q dot on pins and function-based mobilizers).
          SimTK::State probe = s;
          for (int c2 = 0; c2 < n; ++c2) m.setSpeed(probe, c2, c2 == c ? 1.0 : 0.0);
          const double force = ~f * probe.getU();
          EXPECT_NEAR(force, -dl_dq, tolerance) << m.model().coordinates[c].name;
          power += dl_dq * m.speed(s, c);
        }
        EXPECT_NEAR(path.lengtheningSpeed(s), power, 10 * tolerance);
      }
    }
}

}  // namespace
}  // namespace ehtm
