#pragma once
// Guards of the contraction dynamics, as in umat41: the fibre is not allowed to
// shorten below kFibreLengthMinRel l_CEopt nor to lengthen beyond
// kFibreLengthMaxRel l_CEopt (v_CE is set to 0 there, see contraction_dynamics.h).

namespace ehtm {

constexpr double kFibreLengthMinRel = 0.01;
constexpr double kFibreLengthMaxRel = 1.99;

}  // namespace ehtm
