#pragma once
// A muscle's command between equilibria as schedules (the Kistemaker study's
// and the reach study's): values[0] before the first switch, values[k + 1]
// from switch k, in a row's command form (experiment/kistemaker_protocol.h).

#include <vector>

#include "common/piecewise_linear.h"
#include "experiment/kistemaker_protocol.h"

namespace ehtm {

/// Piecewise constant: the value switches at each switch time.
PiecewiseLinear switching(const std::vector<double>& values,
                          const std::vector<double>& switches);
/// Linear shifts of `duration` from each switch (switching when it is 0).
PiecewiseLinear shifting(const std::vector<double>& values,
                         const std::vector<double>& switches, double duration);
/// The intermittent command: from each switch, piece j holds
/// E_- + g_j (E_+ - E_-) for hold_j, then E_+; each piece clipped to [0, 1]
/// with `clip01` (a STIM).
PiecewiseLinear intermittentPieces(const std::vector<double>& values,
                                   const std::vector<double>& switches,
                                   const IntermittentCommand& c, bool clip01);

}  // namespace ehtm
