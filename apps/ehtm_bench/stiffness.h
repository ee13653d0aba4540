#pragma once
// ehtm_bench's "stiffness" section (stiffness.cpp): what sets the default
// integrator's steps on the 3 s hybrid run.

#include "experiment/kistemaker_study.h"

namespace ehtm::bench {

void benchStiffness(const ArmModel& female, const EquilibriumSet& eps,
                    const KistemakerProtocol& p);

}  // namespace ehtm::bench
