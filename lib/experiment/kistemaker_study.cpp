#include "experiment/kistemaker_study.h"

#include "experiment/kistemaker_page.h"
#include "experiment/kistemaker_report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

#include "common/field_table.h"
#include "common/format_cell.h"
#include "common/input_error.h"
#include "common/input_file.h"
#include "common/output_file.h"
#include "common/simulation_error.h"
#include "common/units.h"
#include "control/muscle_columns.h"
#include "muscle/activation_dynamics.h"

namespace ehtm {

namespace {

bool hasAngles(const EquilibriumSet& eps, const std::vector<double>& angles) {
  for (double a : angles) {
    bool found = false;
    for (const auto& p : eps.equilibria)
      found = found || std::fabs(p.target_deg - a) < 1e-9;
    if (!found) return false;
  }
  return true;
}

bool exists(const std::string& path) {
  return std::ifstream(path).good();
}

// What made a cached equilibrium file: the arm (every field), the search
// settings and the angles; the target's also the transfer and the source's
// key. A cache is reused only where its key file holds the same.
nlohmann::json sourceKey(const KistemakerProtocol& p, const ArmModel& source) {
  return {{"model", armModelTable().write(source)},
          {"optimisation", searchTable().write(p.optimisation)},
          {"angles_deg", p.equilibriumAngles()}};
}
nlohmann::json targetKey(const KistemakerProtocol& p, const ArmModel& source,
                         const ArmModel& target) {
  return {{"source", sourceKey(p, source)},
          {"model", armModelTable().write(target)},
          {"transfer", transferTable().write(kistemakerTransferSettings(p))},
          {"delay_s", p.delay_s},
          {"integrator", integratorTable().write(p.integrator)},
          // What an accuracy of 0 stands for: a new default is a new key.
          {"default_accuracies",
           {IntegratorSettings::kDefaultAccuracy,
            IntegratorSettings::kDefaultDelayedAccuracy}}};
}
std::string keyPath(const std::string& eps_path) {
  return eps_path + ".key.json";
}
// Whether the cache at `eps_path` was made from `key`.
bool cacheFits(const std::string& eps_path, const nlohmann::json& key) {
  if (!exists(eps_path) || !exists(keyPath(eps_path))) return false;
  try {
    return readJsonFile(keyPath(eps_path)) == key;
  } catch (const InputError&) {
    return false;  // a damaged key: the cache is not trusted, it is made again
  }
}
void writeCache(const EquilibriumSet& eps, const std::string& path,
                const nlohmann::json& key) {
  writeEpsFile(eps, path);
  writeTextFile(keyPath(path), key.dump(1) + "\n");
}

std::vector<std::string> seriesColumns(const ArmModel& model) {
  std::vector<std::string> cols{"t", "angle_deg", "omega_deg_s", "reference_deg"};
  for (const ArmMuscle& m : model.muscles)
    appendMuscleColumnNames(studyMuscleColumns(), m.id, &cols);
  return cols;
}

}  // namespace

EquilibriumSet kistemakerSourceEquilibria(const KistemakerProtocol& p,
                                          const ArmModel& source,
                                          const KistemakerStudyOptions& o,
                                          bool* fresh_out) {
  bool fresh_local = true;
  bool* fresh = fresh_out ? fresh_out : &fresh_local;
  const std::vector<double> angles = p.equilibriumAngles();
  const std::string path =
      o.out_dir.empty() ? "" : o.out_dir + "/" + p.source_arm.label + "_eps.json";
  const nlohmann::json key = sourceKey(p, source);
  const auto progress = [&](const std::string& line) {
    if (o.progress) o.progress(line);
  };
  *fresh = path.empty() || o.reoptimise || !cacheFits(path, key);
  if (!path.empty() && !o.reoptimise && exists(path) && *fresh)
    progress(path + " was made from another arm or other settings: optimising again");
  EquilibriumSet eps;
  if (!*fresh) {
    eps = readEpsFile(path, source);
    *fresh = !hasAngles(eps, angles);
  }
  if (!*fresh) {
    progress("equilibria of " + source.name + " from " + path +
             " (--reoptimise to redo)");
    return eps;
  }
  progress("optimising the equilibria of " + source.name + " (" +
           criterionName(p.optimisation.criterion) + ", seed " +
           std::to_string(p.optimisation.seed) + ")");
  SearchOptions s = p.optimisation;
  s.threads = o.threads;
  s.quiet = !o.progress;
  const SearchReport r =
      findEquilibria(source, angles, s, "protocol (start_angle_deg, target_angles_deg)");
  if (!r.all_verified)
    throw SimulationError("an equilibrium of " + source.name + " did not hold");
  if (!path.empty()) writeCache(r.eps, path, key);
  progress("  " + std::to_string(r.evaluations) + " static evaluations, " +
           std::to_string(r.simulations) + " simulations, " +
           formatCell(r.wall_time_s, "%.2f") + " s");
  return r.eps;
}

KistemakerEquilibria kistemakerEquilibria(const KistemakerProtocol& p,
                                          const ArmModel& source, const ArmModel& target,
                                          const KistemakerStudyOptions& o) {
  const auto progress = [&](const std::string& line) {
    if (o.progress) o.progress(line);
  };
  const bool writing = !o.out_dir.empty();
  if (writing) makeOutputFolder(o.out_dir);
  KistemakerEquilibria e;

  // 1. The source arm's equilibria (cached).
  bool fresh = true;
  e.source = kistemakerSourceEquilibria(p, source, o, &fresh);

  // 2. Transfer to the target arm (cached with the source's file).
  const std::string target_eps_path =
      writing ? o.out_dir + "/" + p.target_arm.label + "_eps.json" : "";
  const nlohmann::json target_key = targetKey(p, source, target);
  if (!fresh && cacheFits(target_eps_path, target_key)) {
    e.target = readEpsFile(target_eps_path, target);
    progress("transferred equilibria of " + target.name + " from " + target_eps_path);
  } else {
    progress("transferring to " + target.name + " (" +
             std::to_string(p.transfer_iterations) + " hybrid iterations)");
    const TransferResult r =
        transferEquilibria(source, e.source, target, kistemakerTransferSettings(p));
    e.target = r.eps;
    if (writing) writeCache(e.target, target_eps_path, target_key);
    e.transfer_error_deg = r.angle_error_deg;
    for (std::size_t k = 0; k < r.angle_error_deg.size(); ++k) {
      std::string line = "  iteration " + std::to_string(k + 1) + " angle errors (deg):";
      for (double err : r.angle_error_deg[k]) line += " " + formatCell(err, "%.3f");
      progress(line);
    }
  }
  return e;
}

KistemakerStudyResult runKistemakerStudy(const KistemakerProtocol& p,
                                         const ArmModel& source, const ArmModel& target,
                                         const KistemakerStudyOptions& o) {
  const auto progress = [&](const std::string& line) {
    if (o.progress) o.progress(line);
  };
  const bool writing = !o.out_dir.empty();
  const auto file = [&](const std::string& name) { return o.out_dir + "/" + name; };
  KistemakerStudyResult result;

  // 1, 2. The source arm's equilibria and their transfer (cached).
  const KistemakerEquilibria equilibria = kistemakerEquilibria(p, source, target, o);
  const EquilibriumSet& source_eps = equilibria.source;
  const EquilibriumSet& target_eps = equilibria.target;
  result.transfer_error_deg = equilibria.transfer_error_deg;

  // 3. The reference.
  result.reference = o.reference ? *o.reference : referenceSignal(p);
  result.reference_peak_velocity_deg_s = referencePeakVelocities(result.reference, p);
  if (writing) writeReferenceCsv(result.reference, file("reference.csv"));

  // 4. Every arm and controller; each run's series is written as it ends.
  for (const auto& [arm, model, eps] :
       {std::tuple<const KistemakerArm&, const ArmModel&, const EquilibriumSet&>{
            p.source_arm, source, source_eps},
        std::tuple<const KistemakerArm&, const ArmModel&, const EquilibriumSet&>{
            p.target_arm, target, target_eps}}) {
    KistemakerArmResult& arm_result = result.arms.emplace_back();
    arm_result.label = arm.label;
    arm_result.eps = eps;
    for (const ControllerRow& row : p.controllers) {
      const std::string name = row.label();
      progress("simulating " + arm.label + " with " + name);
      KistemakerControllerResult c;
      c.controller = row;
      c.series.columns = seriesColumns(model);
      c.run = runKistemaker(
          model, eps, row, p, [&](const ArmSystem& a, const SimTK::State& s) {
            std::vector<double> r{s.getTime(), a.angle(s) * kDegPerRad,
                                  a.angularSpeed(s) * kDegPerRad,
                                  sampleAt(result.reference, s.getTime())};
            for (int i = 0; i < a.muscleCount(); ++i)
              appendMuscleColumnValues(studyMuscleColumns(), a.muscle(i).outputs(s), &r);
            c.series.rows.push_back(std::move(r));
          });
      const std::string base = file(arm.label + "_" + name);
      if (writing) {
        writeCsv(c.series, base + ".csv");
        writeSto(c.series, arm.label + "_" + name, base + ".sto");
      }
      if (c.run.stats.failed) {
        throw SimulationError(
            arm.label + " " + name + ": " + c.run.stats.failure +
                (writing ? " (rows up to then are in " + base + ".csv)" : ""),
            c.run.stats.simulated_time_s);
      }
      c.score = scoreRun(c.run, result.reference, p);
      const auto paper = arm.paper_mse_deg2.find(name);
      c.paper_mse_deg2 = paper == arm.paper_mse_deg2.end() ? NAN : paper->second;
      arm_result.runs.push_back(std::move(c));
    }
  }
  result.markdown = kistemakerTableMarkdown(result, p, o);
  if (writing) {
    writeTextFile(file("table.csv"), kistemakerTableCsv(result));
    writeTextFile(file("table.md"), result.markdown);
    if (o.report) writeKistemakerReport(result, source, target, file("report.html"));
  }
  progress("done; results in " + (writing ? o.out_dir : std::string("memory")));
  return result;
}

}  // namespace ehtm
