#include "arm/arm_dynamics.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

#include "arm/eigen_vec3.h"

namespace ehtm {

namespace {

const MuscleHistory kNoHistory{};

}  // namespace

ArmDynamics::ArmDynamics(const ArmModel& model, const ArmSetup& setup,
                         ArmStateLayout layout)
    : model_(model),
      setup_(setup),
      layout_(std::move(layout)),
      axis_(toEigen(model.elbow.axis).normalized()),
      elbow_m_(toEigen(model.elbow.location_m)) {
  const ForearmSegment& f = model.forearm;
  Eigen::Matrix3d I_com;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) I_com(r, c) = f.inertia_about_com_kg_m2[r][c];
  }
  inertia_kg_m2_ = axis_.dot(I_com * axis_) +
                   f.mass_kg * axis_.cross(toEigen(f.com_m) - elbow_m_).squaredNorm();
  for (std::size_t i = 0; i < model.muscles.size(); ++i) {
    const ArmMuscle& m = model.muscles[i];
    Muscle d{MuscleModel(m.params, model.name + ": " + m.id),
             m.type,
             setup.controllers.at(i),
             m.path_length_offset_m,
             {},
             std::nullopt};
    if (m.wrap_cylinder) {
      d.wrap =
          WrapCylinder{toEigen(m.wrap_cylinder->center_m), toEigen(m.wrap_cylinder->axis),
                       m.wrap_cylinder->radius_m, m.wrap_cylinder->sense};
    }
    for (std::size_t k = 0; k + 1 < m.path.size(); ++k) {
      const PathPoint& a = m.path[k];
      const PathPoint& b = m.path[k + 1];
      if (a.body == b.body) {
        d.constant_length_m += (toEigen(b.p_m) - toEigen(a.p_m)).norm();
      } else {
        Crossing c{toEigen(a.p_m), toEigen(b.p_m), a.body == ArmBody::kForearm,
                   b.body == ArmBody::kForearm, std::nullopt};
        if (d.wrap && !c.from_forearm) c.fixed_from = preparedWrapEnd(*d.wrap, c.from);
        d.crossings.push_back(c);
      }
    }
    muscles_.push_back(std::move(d));
  }
}

PathKinematics ArmDynamics::path(int muscle, double angle_rad) const {
  return pathAt(muscles_[muscle], Eigen::AngleAxisd(angle_rad, axis_).toRotationMatrix());
}

PathKinematics ArmDynamics::pathAt(const Muscle& m, const Eigen::Matrix3d& R) const {
  PathKinematics k{m.constant_length_m, 0.0};
  const auto place = [&](const Eigen::Vector3d& p, bool on_forearm) -> Eigen::Vector3d {
    return on_forearm ? Eigen::Vector3d(elbow_m_ + R * (p - elbow_m_)) : p;
  };
  for (const Crossing& c : m.crossings) {
    const Eigen::Vector3d a = place(c.from, c.from_forearm),
                          b = place(c.to, c.to_forearm);
    const WrappedSegment w =
        crossingSegment(m.wrap, c.fixed_from ? &*c.fixed_from : nullptr, a, b);
    k.length_m += w.length_m;
    // The tension pulls the proximal end along u_start and the distal end
    // back along u_end; its torque about the axis per newton.
    if (c.from_forearm) k.moment_arm_m += axis_.dot((a - elbow_m_).cross(w.u_start));
    if (c.to_forearm) k.moment_arm_m -= axis_.dot((b - elbow_m_).cross(w.u_end));
  }
  return k;
}

double ArmDynamics::passiveTorque(const ArmStepContext& context, double t, double q,
                                  double u, const Eigen::Matrix3d& R) const {
  const ElbowJoint& e = model_.elbow;
  double tau = 0.0;
  // Simbody's MobilityLinearStop (Hunt-Crossley-like, never sticking).
  const double k = e.limit_stiffness_N_m_per_rad, d = e.limit_dissipation_s_per_rad;
  if (q > e.range_max_rad) {
    tau += std::min(0.0, -k * (q - e.range_max_rad) * (1 + d * u));
  } else if (q < e.range_min_rad) {
    tau += std::max(0.0, -k * (q - e.range_min_rad) * (1 - d * u));
  }
  if (e.damping_N_m_s_per_rad > 0) tau -= e.damping_N_m_s_per_rad * u;
  if (setup_.gravity) {
    const ForearmSegment& f = model_.forearm;
    tau += axis_.dot((R * (toEigen(f.com_m) - elbow_m_))
                         .cross(f.mass_kg * toEigen(model_.gravity_m_s2)));
  }
  for (const ExternalLoad& load : setup_.loads) {
    const double size = load.schedule.valueOnPiece(context.t_active_s, t);
    if (load.kind == ExternalLoad::Kind::kElbowTorque) {
      tau += size;
    } else {
      tau += axis_.dot(
          (R * (toEigen(load.point_m) - elbow_m_)).cross(size * toEigen(load.direction)));
    }
  }
  if (setup_.joint_lock.enabled) tau += lockTorque(setup_.joint_lock, q, u);
  if (setup_.support.enabled) tau += supportTorque(setup_.support, q, u, context.t_active_s);
  return tau;
}

void ArmDynamics::derivatives(const ArmStepContext& context, double t, const double* y,
                              double* ydot,
                              std::vector<MuscleEvaluation>* muscles) const {
  std::fill(ydot, ydot + layout_.size, 0.0);
  const double q = y[layout_.q], u = y[layout_.u];
  const Eigen::Matrix3d R = Eigen::AngleAxisd(q, axis_).toRotationMatrix();
  double tau = passiveTorque(context, t, q, u, R);
  for (int i = 0; i < muscleCount(); ++i) {
    const Muscle& m = muscles_[i];
    const PathKinematics k = pathAt(m, R);
    const int fibre = layout_.fibre[i], activation = layout_.activation[i];
    const MuscleHistory* h = context.histories.empty() ? nullptr : context.histories[i];
    const MuscleEvaluation e = evaluateMuscle(
        m.model, m.type, m.controller, t, context.t_active_s, h ? *h : kNoHistory,
        k.length_m, -k.moment_arm_m * u, fibre >= 0 ? y[fibre] : 0.0,
        activation >= 0 ? y[activation] : 0.0);
    if (fibre >= 0) ydot[fibre] = e.fibre_state_rate;
    if (activation >= 0) ydot[activation] = e.activation_state_rate;
    tau += e.forces.F_MTU * k.moment_arm_m;
    if (muscles) (*muscles)[i] = e;
  }
  if (!context.locked) {
    ydot[layout_.q] = u;
    ydot[layout_.u] = tau / inertia_kg_m2_;
  }
}

FibreSample ArmDynamics::sample(int i, double t, const MuscleEvaluation& e) const {
  return fibreSample(muscles_[i].model, muscles_[i].type, t, e);
}

}  // namespace ehtm
