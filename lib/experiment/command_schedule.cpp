#include "experiment/command_schedule.h"

#include "control/controller.h"

namespace ehtm {

PiecewiseLinear switching(const std::vector<double>& values,
                          const std::vector<double>& switches) {
  std::vector<PiecewiseLinear::Point> points{{switches.front(), values[0]}};
  for (std::size_t k = 0; k < switches.size(); ++k) {
    if (k > 0) points.push_back({switches[k], values[k]});
    points.push_back({switches[k], values[k + 1]});
  }
  return PiecewiseLinear(points, "equilibrium schedule");
}

PiecewiseLinear shifting(const std::vector<double>& values,
                         const std::vector<double>& switches, double duration) {
  if (duration <= 0) return switching(values, switches);
  std::vector<PiecewiseLinear::Point> points{{switches.front(), values[0]}};
  for (std::size_t k = 0; k < switches.size(); ++k) {
    if (k > 0) points.push_back({switches[k], values[k]});
    points.push_back({switches[k] + duration, values[k + 1]});
  }
  return PiecewiseLinear(points, "lambda shift schedule");
}

PiecewiseLinear intermittentPieces(const std::vector<double>& values,
                                   const std::vector<double>& switches,
                                   const IntermittentCommand& c, bool clip01) {
  std::vector<PiecewiseLinear::Point> points{{switches.front(), values[0]}};
  for (std::size_t k = 0; k < switches.size(); ++k) {
    const double from = values[k], to = values[k + 1];
    double t = switches[k];
    if (k > 0) points.push_back({t, from});
    for (std::size_t j = 0; j < c.levels.size(); ++j) {
      double v = from + c.levels[j] * (to - from);
      if (clip01) v = clamp01(v);
      points.push_back({t, v});
      t += c.hold_s[j];
      points.push_back({t, v});
    }
    points.push_back({t, to});
  }
  return PiecewiseLinear(points, "intermittent command");
}

}  // namespace ehtm
