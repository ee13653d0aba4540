#include "control/muscle_columns.h"

namespace ehtm {

const std::vector<MuscleColumn>& muscleColumns() {
  static const std::vector<MuscleColumn> columns{
      {"stim", "-", "the total STIM fed to the activation dynamics",
       [](const MuscleEvaluation& m) { return m.stim.total; }},
      {"stim_open", "-", "its open-loop part, clamp01(STIM_open)",
       [](const MuscleEvaluation& m) { return m.stim.open_loop; }},
      {"stim_feedback", "-", "the lambda term L as it enters (after gating)",
       [](const MuscleEvaluation& m) { return m.stim.feedback; }},
      {"stim_reflex", "-", "the stretch reflex, 0 or 1",
       [](const MuscleEvaluation& m) { return m.stim.reflex; }},
      {"stim_golgi", "-", "the Golgi tendon organ term G_F (signed, before clipping)",
       [](const MuscleEvaluation& m) { return m.stim.golgi; }},
      {"stim_external", "-", "the external input",
       [](const MuscleEvaluation& m) { return m.stim.external; }},
      {"q", "-", "activity", [](const MuscleEvaluation& m) { return m.q; }},
      {"l_CE", "m", "fibre length", [](const MuscleEvaluation& m) { return m.l_CE; }},
      {"v_CE", "m/s", "fibre velocity",
       [](const MuscleEvaluation& m) { return m.forces.v_CE; }},
      {"l_MTU", "m", "muscle-tendon unit length",
       [](const MuscleEvaluation& m) { return m.l_MTU; }},
      {"F_MTU", "N", "muscle-tendon unit force",
       [](const MuscleEvaluation& m) { return m.forces.F_MTU; }},
  };
  return columns;
}

const std::vector<MuscleColumn>& studyMuscleColumns() {
  static const std::vector<MuscleColumn> columns = [] {
    std::vector<MuscleColumn> picked;
    for (const MuscleColumn& c : muscleColumns()) {
      const std::string n = c.name;
      if (n == "stim" || n == "q" || n == "l_CE" || n == "F_MTU") picked.push_back(c);
    }
    return picked;
  }();
  return columns;
}

void appendMuscleColumnNames(const std::vector<MuscleColumn>& columns,
                             const std::string& id, std::vector<std::string>* names) {
  for (const MuscleColumn& c : columns) names->push_back(id + "_" + c.name);
}

void appendMuscleColumnValues(const std::vector<MuscleColumn>& columns,
                              const MuscleEvaluation& m, std::vector<double>* values) {
  for (const MuscleColumn& c : columns) values->push_back(c.value(m));
}

std::string muscleColumnsMarkdown() {
  std::string md =
      "## Arm run columns\n\n"
      "The CSV of `ehtm simulate` (and `Arm.simulate`'s run) has t [s], angle_deg, "
      "omega_deg_s and, for each muscle, these columns prefixed with its id "
      "(`BILH_stim`, ...); the Kistemaker study's time series have t, angle_deg, "
      "omega_deg_s, reference_deg and the muscle columns";
  for (const MuscleColumn& c : studyMuscleColumns()) md += std::string(" ") + c.name;
  md += ".\n\n| column | unit | meaning |\n|---|---|---|\n";
  for (const MuscleColumn& c : muscleColumns())
    md += std::string("| `") + c.name + "` | " + c.unit + " | " + c.doc + " |\n";
  return md;
}

}  // namespace ehtm
