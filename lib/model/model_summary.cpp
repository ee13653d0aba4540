#include "model/model_summary.h"

#include <cmath>
#include <sstream>

#include "common/format_cell.h"
#include "common/input_error.h"
#include "common/units.h"
#include "model/osim_reader.h"

namespace ehtm {

namespace {

double degrees(double rad) {
  return rad * kDegPerRad;
}

// Six significant digits: a summary, not a round trip.
std::string num(double x) {
  return formatCell(x, "%.6g");
}

}  // namespace

std::string modelSummaryMarkdown(const MultibodyModel& m,
                                 const std::vector<MuscleParameters>& muscles,
                                 const std::vector<std::string>& ignored,
                                 const std::vector<std::string>& adjusted) {
  std::ostringstream o;
  o << "# " << m.name << "\n\nFrom " << m.source << ". Gravity " << num(m.gravity_m_s2[0])
    << " " << num(m.gravity_m_s2[1]) << " " << num(m.gravity_m_s2[2])
    << " m/s^2.\n\n## Bodies\n\n| body | mass (kg) | centre of mass (m) "
       "|\n|---|---|---|\n";
  for (const Body& b : m.bodies)
    o << "| " << b.name << " | " << num(b.mass_kg) << " | " << num(b.com_m[0]) << " "
      << num(b.com_m[1]) << " " << num(b.com_m[2]) << " |\n";
  o << "\n## Joints\n\n| joint | kind | parent | child | coordinates "
       "|\n|---|---|---|---|---|\n";
  for (const Joint& j : m.joints) {
    std::string coords;
    for (int c : j.coordinates)
      coords += (coords.empty() ? "" : ", ") + m.coordinates[c].name;
    o << "| " << j.name << " | " << osimJointTags().name(j.kind) << " | " << j.parent.body
      << " | " << j.child.body << " | " << coords << " |\n";
  }
  o << "\n## Coordinates\n\nRotations in degrees, translations in metres.\n\n"
       "| coordinate | kind | default | range | locked |\n|---|---|---|---|---|\n";
  for (const Coordinate& c : m.coordinates) {
    const bool rot = c.kind == CoordinateKind::kRotational;
    const auto v = [rot](double x) { return num(rot ? degrees(x) : x); };
    o << "| " << c.name << " | " << (rot ? "rotational" : "translational") << " | "
      << v(c.default_value) << " | [" << v(c.range_min) << ", " << v(c.range_max)
      << "] | " << (c.locked ? "yes" : "no") << " |\n";
  }
  if (!m.couplers.empty()) {
    o << "\nCoupled: ";
    for (std::size_t k = 0; k < m.couplers.size(); ++k)
      o << (k ? ", " : "") << m.coordinates[m.couplers[k].dependent].name << " follows "
        << m.coordinates[m.couplers[k].independent].name;
    o << ".\n";
  }
  if (!m.wrap_objects.empty()) {
    o << "\n## Wrap objects\n\n| wrap object | kind | body |\n|---|---|---|\n";
    for (const WrapObject& w : m.wrap_objects)
      o << "| " << w.name << " | " << osimWrapTags().name(w.kind) << " | " << w.frame.body
        << " |\n";
  }
  o << "\n## Muscles\n\nEach becomes an EHTM with the source's F_max, l_CEopt and "
       "l_SEE0; an OpenSim muscle's pennation is not carried, and the elbow format's "
       "muscles keep all their parameters.\n\n| muscle | source class | F_max (N) | "
       "l_CEopt (m) | "
       "l_SEE0 (m) | pennation dropped (deg) | path points | wraps |\n"
       "|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < m.muscles.size(); ++i) {
    const ModelMuscle& x = m.muscles[i];
    const MuscleParameters& p = muscles.at(i);
    o << "| " << x.name << " | " << x.source.class_name << " | " << num(p.F_max) << " | "
      << num(p.l_CEopt) << " | " << num(p.l_SEE0) << " | "
      << num(degrees(x.source.pennation_at_optimal_rad)) << " | " << x.points.size()
      << " | " << x.wraps.size() << " |\n";
  }
  if (!ignored.empty() || !adjusted.empty()) {
    o << "\n## Skipped and adjusted\n\n";
    for (const std::string& s : ignored) o << "- skipped: " << s << "\n";
    for (const std::string& s : adjusted) o << "- adjusted: " << s << "\n";
  }
  return o.str();
}

}  // namespace ehtm
