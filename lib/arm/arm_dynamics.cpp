#include "arm/arm_dynamics.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

#include "arm/eigen_vec3.h"

namespace ehtm {

namespace {

const MuscleHistory kNoHistory{};

}  // namespace

double loadsTorque(const ElbowKinematics& kinematics,
                   const std::vector<ExternalLoad>& loads, double t_active_s, double t,
                   const Eigen::Matrix3d& R) {
  double tau = 0.0;
  for (const ExternalLoad& load : loads) {
    const double size = load.schedule.valueOnPiece(t_active_s, t);
    tau += load.kind == ExternalLoad::Kind::kElbowTorque
               ? size
               : kinematics.forceTorque(toEigen(load.point_m),
                                        size * toEigen(load.direction), R);
  }
  return tau;
}

ArmDynamics::ArmDynamics(const ArmModel& model, const ArmSetup& setup,
                         ArmStateLayout layout)
    : model_(model), setup_(setup), layout_(std::move(layout)), kinematics_(model) {
  for (std::size_t i = 0; i < model.muscles.size(); ++i) {
    const ArmMuscle& m = model.muscles[i];
    muscles_.push_back({MuscleModel(m.params, model.name + ": " + m.id), m.type,
                        setup.controllers.at(i)});
  }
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
  if (setup_.gravity) tau += kinematics_.gravityTorque(R);
  tau += loadsTorque(kinematics_, setup_.loads, context.t_active_s, t, R);
  if (setup_.joint_lock.enabled) tau += lockTorque(setup_.joint_lock, q, u);
  if (setup_.support.enabled)
    tau += supportTorque(setup_.support, q, u, context.t_active_s);
  return tau;
}

void ArmDynamics::derivatives(const ArmStepContext& context, double t, const double* y,
                              double* ydot,
                              std::vector<MuscleEvaluation>* muscles) const {
  std::fill(ydot, ydot + layout_.size, 0.0);
  const double q = y[layout_.q], u = y[layout_.u];
  const Eigen::Matrix3d R = kinematics_.rotation(q);
  double tau = passiveTorque(context, t, q, u, R);
  thread_local std::vector<PathKinematics> paths;
  paths.resize(static_cast<std::size_t>(muscleCount()));
  kinematics_.paths(R, paths.data());
  for (int i = 0; i < muscleCount(); ++i) {
    const Muscle& m = muscles_[i];
    const PathKinematics& k = paths[static_cast<std::size_t>(i)];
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
    ydot[layout_.u] = tau / kinematics_.inertia();
  }
}

FibreSample ArmDynamics::sample(int i, double t, const MuscleEvaluation& e,
                                const double* extension) const {
  FibreSample s = fibreSample(muscles_[i].model, muscles_[i].type, t, e);
  const int fibre = layout_.fibre[i];
  if (extension != nullptr && fibre >= 0)
    s.l_CE_extension = extension[fibre] * muscles_[i].model.params().l_CEopt;
  return s;
}

}  // namespace ehtm
