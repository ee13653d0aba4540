#include "muscle/muscle_parameters.h"

namespace ehtm {

MuscleParameters withTable1Defaults(double F_max, double l_CEopt, double l_SEE0) {
  MuscleParameters p;
  p.F_max = F_max;
  p.l_CEopt = l_CEopt;
  p.l_SEE0 = l_SEE0;
  p.dF_SEE0 = 0.4 * F_max;
  return p;
}

}  // namespace ehtm
