#pragma once
// Transfer of equilibrium points between arms (paper section 4.4, appendix
// D.2), with no optimiser on the target arm:
//  1. each lambda target is scaled by the ratio of that muscle's
//     l_MTU,opt = l_CEopt + l_SEE0 in the two models (the paper's rule; the
//     same rule the paper used to derive Table 6 from Table 5);
//  2. the hybrid controller (Kistemaker's, Eq. 5) runs on the target arm from
//     rest at the target angle, open-loop stimulation = the current estimate
//     (first: the source's), for t1; each muscle's final total stimulation
//     becomes the next estimate. Repeated `iterations` times.
// The angle error |phi(t1) - target| is recorded per iteration. Read models
// (several coordinates) transfer the same way, posture by posture.

#include <vector>

#include "arm/arm_model.h"
#include "common/field_table.h"
#include "control/controller.h"
#include "model/multibody_model.h"
#include "optimise/eps_file.h"
#include "sim/integrator_settings.h"

namespace ehtm {

struct TransferSettings {
  int iterations{3};
  double kp{kDefaultKp};
  double kd_s{kDefaultKd_s};
  double delay_s{0.0};
  IntegratorSettings integrator{};
};

/// The transfer's settings, one table (the options of `ehtm transfer`, a dict
/// from Python).
const FieldTable<TransferSettings>& transferTable();

struct TransferResult {
  EquilibriumSet
      eps;  ///< on the target arm: final stimulations, scaled lambdas, achieved angles
  std::vector<std::vector<double>> angle_error_deg;  ///< [iteration][equilibrium]
};

/// l_MTU,opt(to) / l_MTU,opt(from) of one muscle.
double lambdaScale(const ArmMuscle& from, const ArmMuscle& to);

/// InputError for settings out of range or muscles without a counterpart;
/// SimulationError if a run on the target arm fails.
TransferResult transferEquilibria(const ArmModel& from, const EquilibriumSet& eps,
                                  const ArmModel& to, const TransferSettings& settings);

/// The same between two read models with the same muscles (by name) and the
/// free coordinates of the equilibria's postures: the hybrid from rest at
/// each posture on the target model; the error per iteration is the largest
/// distance of a free coordinate from its target [deg, or m]. InputError for
/// a muscle or coordinate without a counterpart.
TransferResult transferEquilibria(const MultibodyModel& from,
                                  const std::vector<MuscleParameters>& from_muscles,
                                  const EquilibriumSet& eps, const MultibodyModel& to,
                                  const std::vector<MuscleParameters>& to_muscles,
                                  const TransferSettings& settings);

}  // namespace ehtm
