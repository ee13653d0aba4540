#pragma once
// Parameters of one extended Hill-type muscle-tendon unit (EHTM), SI units.
// Defaults are the paper's Table 1 (non-specific parameters, Bayer et al. 2017)
// converted to SI; F_max, l_CEopt, l_SEE0 and dF_SEE0 are muscle specific and
// must be set (dF_SEE0 = 0.4 F_max by the paper's Eq. 2, see withTable1Defaults).

#include <string>

namespace ehtm {

/// The contraction model of a muscle element: the four-element EHTM, or the
/// three-element Hill baseline on a rigid tendon (muscle/hill3_muscle.h),
/// which has no fibre state: l_CE = l_MTU - l_SEE0.
enum class MuscleType { kEhtm, kHill3 };

enum class ActivationModel {
  kZajac,            ///< Zajac (1989) with floor q0, state q (Eq. C14)
  kHatze,            ///< Hatze (1977), state gamma, length-dependent rho (Eqs. C15-C17)
  kHatzeSimplified,  ///< Hatze with rho = c eta l_CE/l_CEopt (Rockenfeller & Guenther
                     ///< 2018)
  kConstant,  ///< activity q prescribed, no state (umat41's direct-activation option)
};

/// The activation model's name in files: "zajac", "hatze", "hatze_simplified",
/// "constant".
const char* activationModelName(ActivationModel model);

struct ActivationParameters {
  ActivationModel model{ActivationModel::kHatzeSimplified};
  double q0{0.005};     ///< minimum activity [-] (Zajac and Hatze)
  double tau_q{0.025};  ///< Zajac rise time constant [s]
  double beta_q{0.5};   ///< Zajac ratio of rise to fall time constants [-]
  double m{11.3};       ///< Hatze rate of the Ca2+ dynamics [1/s]
  double c{1.37e-4};    ///< Hatze Ca2+ concentration constant [mol/l]
  double eta{52700.0};  ///< Hatze Ca2+ sensitivity [l/mol] (the paper's "mu" column)
  double k{2.9};        ///< Hatze length-dependence shape constant [-] (original model)
  double q{0.005};      ///< prescribed activity for the constant model [-]
};

struct MuscleParameters {
  // Muscle specific.
  double F_max{0.0};    ///< maximum isometric force [N]
  double l_CEopt{0.0};  ///< optimal fibre length [m]
  double l_SEE0{0.0};   ///< tendon (SEE) rest length [m]
  double dF_SEE0{0.0};  ///< SEE force at the nonlinear-linear transition [N]
  // CE force-length (Eq. A4).
  double dW_des{0.45};   ///< width of the descending limb [-]
  double dW_asc{0.45};   ///< width of the ascending limb [-]
  double nu_CEdes{1.5};  ///< exponent of the descending limb [-]
  double nu_CEasc{3.0};  ///< exponent of the ascending limb [-]
  // CE force-velocity (Eq. A3).
  double A_rel0{0.2};  ///< normalised Hill constant a/F_max [-]
  double B_rel0{2.0};  ///< normalised Hill constant b/l_CEopt [1/s]
  double S_ecc{2.0};   ///< ratio of eccentric to concentric slope at v = 0 [-]
  double F_ecc{1.5};   ///< eccentric force asymptote / isometric force [-]
  // PEE (Eqs. A5, A6).
  double L_PEE0{0.95};  ///< PEE rest length / l_CEopt [-]
  double nu_PEE{2.5};   ///< PEE exponent [-]
  double F_PEE{2.0};    ///< PEE force at l_CEopt (1 + dW_des), in F_max [-]
  // SEE (Eqs. A7, A8).
  double dU_SEEnll{
      0.0425};  ///< relative SEE strain at the nonlinear-linear transition [-]
  double dU_SEEl{
      0.017};  ///< relative SEE strain increase per dF_SEE0 in the linear part [-]
  // SDE (Eqs. A9, A10).
  double D_SE{0.3};   ///< dimensionless damping constant [-]
  double R_SE{0.01};  ///< relative damping at zero force [-]

  ActivationParameters activation{};
};

/// Table 1 parameters with the three muscle-specific values set and
/// dF_SEE0 = 0.4 F_max (Eq. 2).
MuscleParameters withTable1Defaults(double F_max, double l_CEopt, double l_SEE0);

/// Throws InputError naming `context`, the first field out of range, its value
/// and the allowed range. Cross-field conditions name both fields.
void validate(const MuscleParameters& params, const std::string& context);

}  // namespace ehtm
