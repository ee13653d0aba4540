#include "optimise/static_model.h"

#include <Eigen/Eigenvalues>
#include <algorithm>

#include "multibody/model_path.h"
#include "muscle/activation_dynamics.h"
#include "muscle/initial_equilibrium.h"
#include "optimise/static_arm.h"

namespace ehtm {

StaticModel::StaticModel(const SimbodyModel& system,
                         const std::vector<MuscleParameters>& muscles,
                         const std::vector<double>& posture)
    : free_(freeCoordinates(system.model())) {
  const MultibodyModel& model = system.model();
  for (std::size_t m = 0; m < muscles.size(); ++m) {
    muscles_.emplace_back(muscles[m], model.name + ": " + model.muscles[m].name);
    types_.push_back(model.muscles[m].type);
  }
  at_.push_back(sample(system, posture));
  for (int c : free_) {
    for (double sign : {-1.0, 1.0}) {
      std::vector<double> q = posture;
      q[static_cast<std::size_t>(c)] += sign * kStaticStiffnessStepRad;
      at_.push_back(sample(system, q));
    }
  }
}

StaticModel::Sample StaticModel::sample(const SimbodyModel& system,
                                        const std::vector<double>& posture) const {
  const MultibodyModel& model = system.model();
  SimTK::State s = system.defaultState();
  system.setPosture(s, posture);
  system.system().realize(s, SimTK::Stage::Dynamics);  // at rest: u = 0

  // d q / d q_free for each free coordinate, through the couplers.
  const std::size_t n = free_.size(), nc = model.coordinates.size();
  std::vector<std::vector<double>> d(n, std::vector<double>(nc, 0.0));
  for (std::size_t i = 0; i < n; ++i) {
    d[i][static_cast<std::size_t>(free_[i])] = 1.0;
    for (const CoordinateCoupler& k : model.couplers)
      d[i][static_cast<std::size_t>(k.dependent)] =
          k.function.derivative(system.coordinate(s, k.independent)) *
          d[i][static_cast<std::size_t>(k.independent)];
  }
  const auto project = [&](const SimTK::Vector& f, std::size_t i) {
    double sum = 0;
    for (std::size_t c = 0; c < nc; ++c)
      if (d[i][c] != 0.0) sum += d[i][c] * f[system.uIndex(s, static_cast<int>(c))];
    return sum;
  };

  Sample x;
  SimTK::Vector f;
  system.matter().multiplyBySystemJacobianTranspose(
      s, system.system().getRigidBodyForces(s, SimTK::Stage::Dynamics), f);
  f += system.system().getMobilityForces(s, SimTK::Stage::Dynamics);
  for (std::size_t i = 0; i < n; ++i) x.gravity.push_back(project(f, i));
  for (std::size_t m = 0; m < model.muscles.size(); ++m) {
    const ModelPath path(system, static_cast<int>(m));
    const PathGeometry g = path.geometry(s);
    x.l_MTU.push_back(g.length);
    const SimTK::Vector unit = path.unitGeneralizedForces(s, g);
    for (std::size_t i = 0; i < n; ++i) x.r.push_back(project(unit, i));
  }
  return x;
}

std::vector<double> StaticModel::forceAt(const Sample& x, const std::vector<double>& stim,
                                         bool gravity) const {
  const std::size_t n = free_.size();
  std::vector<double> F = gravity ? x.gravity : std::vector<double>(n, 0.0);
  for (std::size_t m = 0; m < muscles_.size(); ++m) {
    const double state = steadyActivationState(muscles_[m].params().activation, stim[m]);
    const double tension = restingMuscle(muscles_[m], types_[m], x.l_MTU[m], state).F_MTU;
    for (std::size_t i = 0; i < n; ++i) F[i] += tension * x.r[m * n + i];
  }
  return F;
}

std::vector<double> StaticModel::force(const std::vector<double>& stim,
                                       bool gravity) const {
  return forceAt(at_[0], stim, gravity);
}

std::vector<double> StaticModel::stiffness(const std::vector<double>& stim,
                                           bool gravity) const {
  const std::size_t n = free_.size();
  std::vector<double> K(n * n);
  for (std::size_t j = 0; j < n; ++j) {
    const std::vector<double> lo = forceAt(at_[1 + 2 * j], stim, gravity);
    const std::vector<double> hi = forceAt(at_[2 + 2 * j], stim, gravity);
    for (std::size_t i = 0; i < n; ++i)
      K[i * n + j] = -(hi[i] - lo[i]) / (2 * kStaticStiffnessStepRad);
  }
  return K;
}

double StaticModel::weakestStiffness(const std::vector<double>& stim,
                                     bool gravity) const {
  const std::vector<double> K = stiffness(stim, gravity);
  const auto n = static_cast<Eigen::Index>(free_.size());
  Eigen::MatrixXd S(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      S(i, j) = 0.5 * (K[static_cast<std::size_t>(i * n + j)] +
                       K[static_cast<std::size_t>(j * n + i)]);
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S, Eigen::EigenvaluesOnly)
      .eigenvalues()
      .minCoeff();
}

std::vector<double> StaticModel::fibreLengths(const std::vector<double>& stim) const {
  std::vector<double> l;
  for (std::size_t m = 0; m < muscles_.size(); ++m) {
    const double state = steadyActivationState(muscles_[m].params().activation, stim[m]);
    l.push_back(restingMuscle(muscles_[m], types_[m], at_[0].l_MTU[m], state).l_CE);
  }
  return l;
}

}  // namespace ehtm
