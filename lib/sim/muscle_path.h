#pragma once
// Where a muscle-tendon unit runs: its length l_MTU, lengthening speed v_MTU,
// and how its tension T acts on the bodies. Implementations: a prescribed
// length over time (single-muscle experiments) and a via-point path on bodies.
//
// The geometry is evaluated once per realization: geometry() returns the
// length and, per body force the path applies, the body, the station's offset
// from the body origin and the force per unit tension (all in Ground), so
// that applying the tension needs no further kinematics.

#include <Simbody.h>

#include <array>

namespace ehtm {

struct PathGeometry {
  static constexpr int kMaxForces = 16;
  static constexpr int kMaxMobilityForces = 8;
  double length{0.0};  ///< l_MTU [m]
  int n_forces{0};
  std::array<SimTK::MobilizedBodyIndex, kMaxForces> body{};
  std::array<SimTK::Vec3, kMaxForces> r_G{};  ///< station - body origin, in Ground [m]
  std::array<SimTK::Vec3, kMaxForces>
      unit_force{};  ///< force per newton of tension, in Ground
  /// Generalized forces a path adds beside its body forces (a point that
  /// moves with a coordinate): the system's u index and the force per newton.
  int n_mobility{0};
  std::array<int, kMaxMobilityForces> u_index{};
  std::array<double, kMaxMobilityForces> unit_mobility_force{};

  void addForce(SimTK::MobilizedBodyIndex b, const SimTK::Vec3& r, const SimTK::Vec3& f) {
    body[n_forces] = b;
    r_G[n_forces] = r;
    unit_force[n_forces] = f;
    ++n_forces;
  }
  void addMobilityForce(int u, double f) {
    u_index[n_mobility] = u;
    unit_mobility_force[n_mobility] = f;
    ++n_mobility;
  }
  /// Adds tension times each unit force to the body forces (torques about
  /// the body origins) and to the mobility forces.
  void applyTension(double tension, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                    SimTK::Vector& mobility_forces) const {
    for (int i = 0; i < n_forces; ++i) {
      const SimTK::Vec3 f = tension * unit_force[i];
      body_forces[body[i]] += SimTK::SpatialVec(r_G[i] % f, f);
    }
    for (int i = 0; i < n_mobility; ++i)
      mobility_forces[u_index[i]] += tension * unit_mobility_force[i];
  }
};

/// The generalized forces of a unit tension along g, one per u: J^T of its
/// body forces plus its mobility forces, so -dl/dq for each coordinate's u
/// (a moment arm for a rotation). Needs Stage::Position.
inline SimTK::Vector unitGeneralizedForces(const SimTK::SimbodyMatterSubsystem& matter,
                                           const SimTK::State& s, const PathGeometry& g) {
  SimTK::Vector_<SimTK::SpatialVec> body_forces(
      matter.getNumBodies(), SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0)));
  SimTK::Vector mobility(s.getNU(), 0.0), f;
  g.applyTension(1.0, body_forces, mobility);
  matter.multiplyBySystemJacobianTranspose(s, body_forces, f);
  return f + mobility;
}

class MusclePath {
 public:
  virtual ~MusclePath() = default;
  /// Length and force directions; needs Stage::Position.
  virtual PathGeometry geometry(const SimTK::State& s) const = 0;
  /// v_MTU = d l_MTU / dt [m/s] for that geometry; needs Stage::Velocity.
  virtual double speed(const SimTK::State& s, const PathGeometry& g) const = 0;
  double length(const SimTK::State& s) const { return geometry(s).length; }
};

}  // namespace ehtm
