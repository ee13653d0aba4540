#pragma once
// A validated muscle: its parameters and the constants derived from them once
// (Eqs. A6, A8, A10). Immutable after construction; cheap to copy.

#include <string>

#include "muscle/muscle_parameters.h"

namespace ehtm {

struct DerivedConstants {
  double l_PEE0{};    ///< PEE rest length L_PEE0 l_CEopt [m]
  double K_PEE{};     ///< PEE stiffness [N/m^nu_PEE] (Eq. A6)
  double l_SEEnll{};  ///< SEE length at the nonlinear-linear transition [m] (Eq. A8)
  double nu_SEE{};    ///< SEE toe exponent dU_SEEnll / dU_SEEl [-] (Eq. A8)
  double K_SEEnl{};   ///< SEE toe stiffness [N/m^nu_SEE] (Eq. A8)
  double K_SEEl{};    ///< SEE linear stiffness [N/m] (Eq. A8)
  double d_SEmax{};   ///< maximum SDE damping [N s/m] (Eq. A10)
};

DerivedConstants deriveConstants(const MuscleParameters& p);

class MuscleModel {
 public:
  /// Validates `params` (InputError naming `context` on failure).
  explicit MuscleModel(const MuscleParameters& params,
                       const std::string& context = "muscle parameters");

  const MuscleParameters& params() const { return params_; }
  const DerivedConstants& derived() const { return derived_; }

 private:
  MuscleParameters params_;
  DerivedConstants derived_;
};

}  // namespace ehtm
