// `ehtm kistemaker`: the whole study of the paper's section 3.2.

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "arm/arm_system.h"
#include "common/input_error.h"
#include "ehtm/commands.h"
#include "experiment/kistemaker_study.h"
#include "optimise/equilibrium_search.h"
#include "optimise/transfer.h"

namespace ehtm::cli {

namespace {

struct KistemakerOptions {
  std::string out{"results/kistemaker"};
  std::string protocol{"experiments/kistemaker2006/protocol.json"};
  std::string female_model{"models/viva_female_arm.json"};
  std::string male_model{"models/thums_v3_male_arm.json"};
  std::string reference;
  std::string write_reference;
  bool reoptimise{false}, quiet{false};
  int threads{2};
};

// The paper's published MSEs (deg^2), section 3.2; its hybrid is Kistemaker's.
double paperMse(const std::string& arm, ControllerType c) {
  if (arm == "viva_female" && c == ControllerType::kAlpha) return 276.45;
  if (arm == "viva_female" && c == ControllerType::kHybridKistemaker) return 19.04;
  if (arm == "thums_v3_male" && c == ControllerType::kAlpha) return 818.59;
  if (arm == "thums_v3_male" && c == ControllerType::kHybridKistemaker) return 549.47;
  return NAN;
}

bool hasAngles(const EpsFile& eps, const std::vector<double>& angles) {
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

struct Table {
  std::FILE* csv;
  std::string md;
};

std::string cell(double v, const char* fmt) {
  if (std::isnan(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

void writeTimeSeries(const std::string& base, const ArmModel& model,
                     const std::vector<std::vector<double>>& rows) {
  std::vector<std::string> cols{"angle_deg", "omega_deg_s", "reference_deg"};
  for (const ArmMuscle& m : model.muscles) {
    for (const char* c : {"stim", "q", "l_CE", "F_MTU"}) cols.push_back(m.id + "_" + c);
  }
  std::ofstream csv(base + ".csv"), sto(base + ".sto");
  if (!csv || !sto) throw InputError(base + ".csv: cannot open for writing");
  csv.precision(10);
  sto.precision(10);
  csv << "t";
  sto << base.substr(base.find_last_of('/') + 1) << "\nversion=1\nnRows=" << rows.size()
      << "\nnColumns=" << cols.size() + 1 << "\ninDegrees=yes\nendheader\ntime";
  for (const std::string& c : cols) {
    csv << "," << c;
    sto << "\t" << c;
  }
  csv << "\n";
  sto << "\n";
  for (const auto& r : rows) {
    for (std::size_t i = 0; i < r.size(); ++i) {
      csv << (i ? "," : "") << r[i];
      sto << (i ? "\t" : "") << r[i];
    }
    csv << "\n";
    sto << "\n";
  }
}

void runKistemakerStudy(const KistemakerOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
        .count();
  };
  const KistemakerProtocol p = readKistemakerProtocol(o.protocol);
  if (!o.write_reference.empty()) {
    writeReferenceCsv(referenceSignal(p), o.write_reference);
    std::printf("wrote %s\n", o.write_reference.c_str());
    return;
  }
  const auto progress = [&](const std::string& what) {
    if (!o.quiet) std::fprintf(stderr, "[%6.2f s] %s\n", elapsed(), what.c_str());
  };
  makeFolder(o.out);
  const ArmModel female = readArmModel(o.female_model);
  const ArmModel male = readArmModel(o.male_model);
  const std::vector<double> angles = p.equilibriumAngles();

  // 1. The female arm's equilibria (cached).
  const std::string female_eps_path = o.out + "/viva_female_eps.json";
  EpsFile female_eps;
  bool fresh = o.reoptimise || !exists(female_eps_path);
  if (!fresh) {
    female_eps = readEpsFile(female_eps_path, female);
    fresh = !hasAngles(female_eps, angles);
  }
  if (fresh) {
    progress("optimising the equilibria of " + female.name + " (" +
             criterionName(p.criterion) + ", seed " + std::to_string(p.seed) + ")");
    SearchOptions s = kistemakerSearchOptions(p);
    s.threads = o.threads;
    s.quiet = o.quiet;
    const SearchReport r = findEquilibria(female, angles, s);
    if (!r.all_verified)
      throw SimulationFailed("an equilibrium of " + female.name + " did not hold");
    female_eps = r.eps;
    writeEpsFile(female_eps, female_eps_path);
    progress("  " + std::to_string(r.evaluations) + " static evaluations, " +
             std::to_string(r.simulations) + " simulations, " +
             cell(r.wall_time_s, "%.2f") + " s");
  } else {
    progress("equilibria of " + female.name + " from " + female_eps_path +
             " (--reoptimise to redo)");
  }

  // 2. Transfer to the male arm (cached with the female file).
  const std::string male_eps_path = o.out + "/thums_v3_male_eps.json";
  EpsFile male_eps;
  if (!fresh && exists(male_eps_path)) {
    male_eps = readEpsFile(male_eps_path, male);
    progress("transferred equilibria of " + male.name + " from " + male_eps_path);
  } else {
    progress("transferring to " + male.name + " (" +
             std::to_string(p.transfer_iterations) + " hybrid iterations)");
    TransferSettings t;
    t.iterations = p.transfer_iterations;
    t.kp = p.kp;
    t.kd_s = p.kd_s;
    const TransferResult r = transferEquilibria(female, female_eps, male, t);
    male_eps = r.eps;
    writeEpsFile(male_eps, male_eps_path);
    for (std::size_t k = 0; k < r.angle_error_deg.size(); ++k) {
      std::string line = "  iteration " + std::to_string(k + 1) + " angle errors (deg):";
      for (double e : r.angle_error_deg[k]) line += " " + cell(e, "%.3f");
      progress(line);
    }
  }

  // 3. The reference.
  const Signal reference =
      o.reference.empty() ? referenceSignal(p) : readReferenceCsv(o.reference);
  writeReferenceCsv(reference, o.out + "/reference.csv");

  // 4. Every arm and controller.
  std::FILE* csv = std::fopen((o.out + "/table.csv").c_str(), "w");
  if (csv == nullptr) throw InputError(o.out + "/table.csv: cannot open for writing");
  std::fprintf(csv,
               "arm,controller,mse_deg2,paper_mse_deg2,peak_velocity_step1_deg_s,"
               "peak_velocity_step2_deg_s,settling_time_step1_s,settling_time_step2_s\n");
  std::string md =
      "# Kistemaker et al. (2006) fast elbow movements: scores\n\n"
      "MSE of the elbow angle over 0-" +
      cell(p.end_time_s, "%g") + " s on a " + cell(1000 * p.score_dt_s, "%g") +
      " ms grid, in deg^2. **Ours are measured against " +
      (o.reference.empty()
           ? std::string("the reconstructed minimum-jerk reference "
                         "(experiments/kistemaker2006/README.md), not against "
                         "Kistemaker's measured trajectories")
           : "the reference " + o.reference) +
      "**; the paper's values (its section 3.2) were measured against the experiment. "
      "Peak angular velocity per step; settling time into a " +
      cell(p.settling_band_deg, "%g") +
      " deg band around the step's target, held until the next switch (empty: never).\n\n"
      "| arm | controller | MSE (deg^2) | paper MSE (deg^2) | peak velocity step 1 "
      "(deg/s) | "
      "peak velocity step 2 (deg/s) | settling step 1 (s) | settling step 2 (s) |\n"
      "|---|---|---|---|---|---|---|---|\n";
  std::string ratios;
  for (const auto& [arm_name, model, eps] :
       {std::tuple<std::string, const ArmModel&, const EpsFile&>{"viva_female", female,
                                                                 female_eps},
        std::tuple<std::string, const ArmModel&, const EpsFile&>{"thums_v3_male", male,
                                                                 male_eps}}) {
    std::array<double, 2> alpha_peak{NAN, NAN}, hybrid_peak{NAN, NAN};
    for (ControllerType type :
         {ControllerType::kAlpha, ControllerType::kLambda,
          ControllerType::kHybridKistemaker, ControllerType::kHybridStandard}) {
      progress("simulating " + arm_name + " with " + controllerTypeName(type));
      std::vector<std::vector<double>> rows;
      const KistemakerRun run = runKistemaker(
          model, eps, type, p, [&](const ArmSystem& arm, const SimTK::State& s) {
            std::vector<double> r{s.getTime(), arm.angle(s) * 180 / M_PI,
                                  arm.angularSpeed(s) * 180 / M_PI,
                                  sampleAt(reference, s.getTime())};
            for (int i = 0; i < arm.muscleCount(); ++i) {
              const MuscleOutputs& m = arm.muscle(i).outputs(s);
              r.insert(r.end(), {m.stim.total, m.q, m.l_CE, m.forces.F_MTU});
            }
            for (double v : r) {
              if (!std::isfinite(v)) throw std::runtime_error("an output is not finite");
            }
            rows.push_back(r);
          });
      const std::string base = o.out + "/" + arm_name + "_" + controllerTypeName(type);
      writeTimeSeries(base, model, rows);
      if (run.stats.failed) {
        throw SimulationFailed(arm_name + " " + controllerTypeName(type) + ": " +
                               run.stats.failure + " (rows up to then are in " + base +
                               ".csv)");
      }
      const KistemakerScore sc = scoreRun(run, reference, p);
      const double paper = paperMse(arm_name, type);
      // Steps 1 and 2 have columns; a protocol with fewer steps leaves them empty.
      const auto step = [](const std::vector<double>& v, std::size_t k) {
        return k < v.size() ? v[k] : NAN;
      };
      const auto settle = [&](std::size_t k) {
        const double t = step(sc.settling_time_s, k);
        return t < 0 ? NAN : t;
      };
      const double peak1 = step(sc.peak_velocity_deg_s, 0);
      const double peak2 = step(sc.peak_velocity_deg_s, 1);
      std::fprintf(csv, "%s,%s,%.4f,%s,%s,%s,%s,%s\n", arm_name.c_str(),
                   controllerTypeName(type), sc.mse_deg2, cell(paper, "%.2f").c_str(),
                   cell(peak1, "%.2f").c_str(), cell(peak2, "%.2f").c_str(),
                   cell(settle(0), "%.3f").c_str(), cell(settle(1), "%.3f").c_str());
      md += "| " + arm_name + " | " + controllerTypeName(type) + " | " +
            cell(sc.mse_deg2, "%.2f") + " | " + cell(paper, "%.2f") + " | " +
            cell(peak1, "%.1f") + " | " + cell(peak2, "%.1f") + " | " +
            cell(settle(0), "%.3f") + " | " + cell(settle(1), "%.3f") + " |\n";
      if (type == ControllerType::kAlpha) alpha_peak = {peak1, peak2};
      if (type == ControllerType::kHybridKistemaker) hybrid_peak = {peak1, peak2};
    }
    if (std::isfinite(alpha_peak[1])) {
      ratios += "- " + arm_name +
                ": hybrid (Kistemaker) / alpha peak velocity on step 2 = " +
                cell(hybrid_peak[1] / alpha_peak[1], "%.2f") +
                " (the paper reports more than 2.5); on step 1 = " +
                cell(hybrid_peak[0] / alpha_peak[0], "%.2f") + "\n";
    }
  }
  std::fclose(csv);
  md += "\n" + ratios;
  std::ofstream(o.out + "/table.md") << md;
  std::printf("%s", md.c_str());
  progress("done; results in " + o.out);
}

}  // namespace

void addKistemakerCommand(CLI::App& app) {
  auto opt = std::make_shared<KistemakerOptions>();
  CLI::App* cmd = app.add_subcommand(
      "kistemaker",
      "The fast elbow movements of Kistemaker et al. (2006), end to end: optimise the "
      "female "
      "arm's equilibria (45, 95, 145 deg), derive the lambda targets, transfer them to "
      "the male "
      "arm, simulate alpha, lambda and both hybrids on both arms, score them against the "
      "reference (MSE, peak velocity, settling time) beside the paper's values. Writes "
      "table.md, table.csv, <arm>_<controller>.csv/.sto, the equilibrium files (reused "
      "by the "
      "next run) and reference.csv into --out.");
  cmd->add_option("--out", opt->out, "output folder")->capture_default_str();
  cmd->add_option("--protocol", opt->protocol, "study protocol (JSON)")
      ->capture_default_str();
  cmd->add_option("--female-model", opt->female_model, "source arm")
      ->capture_default_str();
  cmd->add_option("--male-model", opt->male_model, "target arm")->capture_default_str();
  cmd->add_option(
      "--reference", opt->reference,
      "measured reference trajectory, CSV with t [s], angle_deg (replaces the "
      "reconstruction)");
  cmd->add_option(
      "--write-reference", opt->write_reference,
      "only write the protocol's reconstructed reference to this CSV and stop");
  cmd->add_flag("--reoptimise", opt->reoptimise,
                "optimise again even if the equilibrium files exist");
  cmd->add_option("--threads", opt->threads, "threads for the optimisation")
      ->capture_default_str();
  cmd->add_flag("--quiet", opt->quiet, "no progress display");
  cmd->callback([opt]() { runKistemakerStudy(*opt); });
}

}  // namespace ehtm::cli
