// `ehtm simulate` and `ehtm torque-angle`: the nine-muscle arm.

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include <fstream>
#include <nlohmann/json.hpp>

#include "arm/arm_protocol.h"
#include "arm/arm_system.h"
#include "arm/calibration.h"
#include "arm/torque_angle.h"
#include "common/input_error.h"
#include "ehtm/commands.h"
#include "ehtm/csv_writer.h"
#include "muscle/muscle_file.h"

namespace ehtm::cli {

namespace {

constexpr double kDeg = 180.0 / M_PI;

struct SimulateOptions {
  std::string model, protocol, out;
};

void runSimulate(const SimulateOptions& o) {
  const ArmModel model = readArmModel(o.model);
  const ArmProtocol protocol = readArmProtocol(o.protocol, model);
  const ArmSystem arm(model, protocol.setup);
  const SimTK::State s0 = arm.initialState(protocol.start_angle_rad,
                                           initialActivationStates(model, protocol));

  std::string header = "t,angle_deg,omega_deg_s";
  for (const ArmMuscle& m : model.muscles) {
    for (const char* c : {"stim", "stim_open", "stim_feedback", "stim_reflex",
                          "stim_external", "q", "l_CE", "v_CE", "l_MTU", "F_MTU"}) {
      header += "," + m.id + "_" + c;
    }
  }
  CsvWriter csv(o.out, header);
  std::vector<double> row;
  const SimulationStats stats =
      arm.run(s0, protocol.integrator, protocol.duration_s, protocol.dt_out_s,
              [&](const SimTK::State& s) {
                row = {s.getTime(), arm.angle(s) * kDeg, arm.angularSpeed(s) * kDeg};
                for (int i = 0; i < arm.muscleCount(); ++i) {
                  const MuscleOutputs& m = arm.muscle(i).outputs(s);
                  row.insert(row.end(), {m.stim.total, m.stim.open_loop, m.stim.feedback,
                                         m.stim.reflex, m.stim.external, m.q, m.l_CE,
                                         m.forces.v_CE, m.l_MTU, m.forces.F_MTU});
                }
                for (double v : row) {
                  if (!std::isfinite(v))
                    throw std::runtime_error("an output is not finite");
                }
                csv.row(row);
              });
  reportRun("ehtm simulate", stats, o.out);
}

struct TorqueAngleOptions {
  std::string model, out;
};

void runTorqueAngle(const TorqueAngleOptions& o) {
  const ArmModel model = readArmModel(o.model);
  const auto rows = torqueAngle(model, 0.0, 150.0, 5.0);
  std::string header = "angle_deg";
  for (const ArmMuscle& m : model.muscles) {
    header += "," + m.id + "_F_N," + m.id + "_moment_arm_m," + m.id + "_torque_N_m";
  }
  header += ",flexor_torque_N_m,extensor_torque_N_m";
  CsvWriter csv(o.out, header);
  const TorqueAngleRow* flex_peak = &rows.front();
  const TorqueAngleRow* ext_peak = &rows.front();
  for (const TorqueAngleRow& r : rows) {
    std::vector<double> v{r.angle_deg};
    for (std::size_t i = 0; i < r.force_N.size(); ++i) {
      v.insert(v.end(), {r.force_N[i], r.moment_arm_m[i], r.torque_N_m[i]});
    }
    v.insert(v.end(), {r.flexor_torque_N_m, r.extensor_torque_N_m});
    csv.row(v);
    if (r.flexor_torque_N_m > flex_peak->flexor_torque_N_m) flex_peak = &r;
    if (r.extensor_torque_N_m > ext_peak->extensor_torque_N_m) ext_peak = &r;
  }
  std::printf(
      "%s: peak flexor torque %.1f N m at %.0f deg, peak extensor torque %.1f N m at "
      "%.0f deg (%s)\n",
      model.name.c_str(), flex_peak->flexor_torque_N_m, flex_peak->angle_deg,
      ext_peak->extensor_torque_N_m, ext_peak->angle_deg, o.out.c_str());
}

struct CalibrateOptions {
  std::string model, out;
  double target_deg{90.0};
};

void runCalibrate(const CalibrateOptions& o) {
  nlohmann::json file = readJsonFile(o.model);
  const ArmModel model = readArmModel(o.model);
  const CalibrationResult r = calibratePathOffsets(model, o.target_deg);
  for (std::size_t i = 0; i < model.muscles.size(); ++i) {
    file["muscles"][i]["path_length_offset_m"] = r.model.muscles[i].path_length_offset_m;
  }
  file["provenance"]["calibration_angle_deg"] = {{"flexor", r.theta_c_flexor_deg},
                                                 {"extensor", r.theta_c_extensor_deg}};
  file["provenance"]["torque_peak_deg"] = {{"flexor", r.peak_flexor_deg},
                                           {"extensor", r.peak_extensor_deg}};
  std::ofstream out(o.out);
  if (!out) throw InputError(o.out + ": cannot open the file for writing");
  out << file.dump(1) << "\n";
  std::printf(
      "%s: theta_c flexors %.0f deg (torque peak %.0f deg), extensors %.0f deg (peak "
      "%.0f deg); wrote %s\n",
      model.name.c_str(), r.theta_c_flexor_deg, r.peak_flexor_deg, r.theta_c_extensor_deg,
      r.peak_extensor_deg, o.out.c_str());
}

}  // namespace

void addArmCommands(CLI::App& app) {
  auto sim = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Simulate the arm under a protocol. Writes a CSV with t [s], angle_deg, "
      "omega_deg_s and, "
      "per muscle (prefixed with its id), stim (the total STIM) and its sources "
      "stim_open, "
      "stim_feedback (the lambda term as it enters), stim_reflex, stim_external [-], q "
      "[-], "
      "l_CE [m], v_CE [m/s], l_MTU [m], F_MTU [N]; a summary line on stderr.");
  cmd->add_option("--model", sim->model,
                  "arm model file (JSON), e.g. models/viva_female_arm.json")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--protocol", sim->protocol,
                  "protocol file (JSON), e.g. experiments/examples/*.json")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", sim->out, "output CSV file")->required();
  cmd->callback([sim]() { runSimulate(*sim); });

  auto ta = std::make_shared<TorqueAngleOptions>();
  CLI::App* tcmd = app.add_subcommand(
      "torque-angle",
      "Isometric elbow torque at full activation for 0..150 deg in 5 deg steps: per "
      "muscle the "
      "MTU force [N], moment arm [m] and torque [N m] with the fibre in equilibrium, and "
      "the "
      "summed flexor and extensor torques [N m]; prints the peaks' angles.");
  tcmd->add_option("--model", ta->model, "arm model file (JSON)")
      ->required()
      ->check(CLI::ExistingFile);
  tcmd->add_option("--out", ta->out, "output CSV file")->required();
  tcmd->callback([ta]() { runTorqueAngle(*ta); });

  auto cal = std::make_shared<CalibrateOptions>();
  CLI::App* ccmd = app.add_subcommand(
      "calibrate",
      "Set each muscle's path_length_offset_m by the calibration rule "
      "(lib/arm/calibration.h): "
      "per functional group, fully active fibres at l_CEopt at an angle theta_c chosen "
      "so "
      "that the group's isometric torque peaks closest to the target angle.");
  ccmd->add_option("--model", cal->model, "arm model file (JSON)")
      ->required()
      ->check(CLI::ExistingFile);
  ccmd->add_option("--out", cal->out, "output model file (may be the same file)")
      ->required();
  ccmd->add_option("--target-deg", cal->target_deg, "angle of the torque peaks [deg]")
      ->capture_default_str();
  ccmd->callback([cal]() { runCalibrate(*cal); });
}

}  // namespace ehtm::cli
