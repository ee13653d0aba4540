#pragma once
// A read model at rest, algebraically (StaticArm for any model): at a
// posture, with every fibre in force equilibrium (v_CE = v_MTU = 0) at the
// steady activation of its STIM, the generalized forces on the free
// coordinates are functions of the stimulations alone:
//   F_i(u) = G_i + sum_m F_MTU,m(u_m, l_MTU,m) r_m,i,
// G the gravity's and r_m,i the generalized force of a unit tension of
// muscle m (its moment arm, -dl_MTU/dq_i). A free coordinate is neither
// locked nor a coupler's dependent; a dependent's force enters its
// independent's through the coupler's slope (virtual work along the
// posture's own coordinate). The stiffness is K = -dF/dq by central
// differences of the posture, each fibre re-equilibrated, the activations
// held: the low-frequency joint stiffness.

#include <vector>

#include "multibody/simbody_model.h"
#include "muscle/muscle_model.h"
#include "muscle/muscle_parameters.h"

namespace ehtm {

class StaticModel {
 public:
  /// `system` is the model's Simbody system without muscle forces (its own
  /// forces are gravity, stops and dampers); `posture` a value per model
  /// coordinate [rad or m], the dependents' ignored. Paths and gravity are
  /// computed once here, at the posture and at +- h on each free coordinate.
  StaticModel(const SimbodyModel& system, const std::vector<MuscleParameters>& muscles,
              const std::vector<double>& posture);

  const std::vector<int>& free() const { return free_; }
  /// F per free coordinate [N m or N] at STIM per muscle; gravity if asked.
  /// NoFibreEquilibrium if a muscle has none.
  std::vector<double> force(const std::vector<double>& stim, bool gravity) const;
  /// K [row i: -dF_i/dq_j], free x free, row-major.
  std::vector<double> stiffness(const std::vector<double>& stim, bool gravity) const;
  /// The smallest eigenvalue of K's symmetric part: the stiffness in the
  /// weakest direction (a unit load's largest displacement is its inverse).
  double weakestStiffness(const std::vector<double>& stim, bool gravity) const;
  /// The equilibrium fibre lengths at the posture [m] (the lambda targets).
  std::vector<double> fibreLengths(const std::vector<double>& stim) const;
  /// Each muscle's l_MTU at the posture [m].
  const std::vector<double>& pathLengths() const { return at_[0].l_MTU; }

 private:
  struct Sample {
    std::vector<double> l_MTU;    ///< per muscle
    std::vector<double> r;        ///< [muscle * free + i]
    std::vector<double> gravity;  ///< per free coordinate
  };
  Sample sample(const SimbodyModel& system, const std::vector<double>& posture) const;
  std::vector<double> forceAt(const Sample& x, const std::vector<double>& stim,
                              bool gravity) const;

  std::vector<int> free_;
  std::vector<MuscleModel> muscles_;
  std::vector<MuscleType> types_;
  /// [0] the posture, [1 + 2 i] at -h on free coordinate i, [2 + 2 i] at +h.
  std::vector<Sample> at_;
};

}  // namespace ehtm
