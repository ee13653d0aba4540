#include "arm/arm_outputs.h"

#include <functional>
#include <nlohmann/json.hpp>

#include "arm/arm_system.h"
#include "common/field_table.h"
#include "common/input_error.h"
#include "common/motion_file.h"
#include "common/output_file.h"
#include "common/units.h"
#include "control/muscle_columns.h"

namespace ehtm {

std::vector<std::string> armRunColumns(const ArmModel& model) {
  std::vector<std::string> cols{"t", "angle_deg", "omega_deg_s"};
  for (const ArmMuscle& m : model.muscles)
    appendMuscleColumnNames(muscleColumns(), m.id, &cols);
  return cols;
}

namespace {

// Runs the protocol, handing each output row (armRunColumns) to `row`.
SimulationStats runArm(const ArmModel& model, const ArmProtocol& protocol,
                       const std::function<void(const std::vector<double>&)>& row) {
  const ArmSystem arm(model, protocol.setup);
  const SimTK::State s0 = arm.initialState(protocol.start_angle_rad,
                                           initialActivationStates(model, protocol));
  std::vector<double> values;
  return arm.run(s0, protocol.integrator, protocol.duration_s, protocol.dt_out_s,
                 [&](const SimTK::State& s) {
                   values = {s.getTime(), arm.angle(s) * kDegPerRad,
                             arm.angularSpeed(s) * kDegPerRad};
                   for (int i = 0; i < arm.muscleCount(); ++i)
                     appendMuscleColumnValues(muscleColumns(), arm.muscle(i).outputs(s),
                                              &values);
                   row(values);
                 });
}

}  // namespace

ArmRun simulateArm(const ArmModel& model, const ArmProtocol& protocol) {
  ArmRun run;
  run.series.columns = armRunColumns(model);
  run.stats = runArm(model, protocol, [&](const std::vector<double>& r) {
    requireFinite(r, run.series.columns, "the run of " + model.name);
    run.series.rows.push_back(r);
  });
  return run;
}

SimulationStats simulateArmCsv(const ArmModel& model, const ArmProtocol& protocol,
                               const std::string& path) {
  CsvFile csv(path, armRunColumns(model));
  MotionFile mot(motionPathBeside(path), model.name, {kElbowCoordinate});
  const SimulationStats stats =
      runArm(model, protocol, [&](const std::vector<double>& r) {
        csv.row(r);
        mot.row(r[0], {r[1]});
      });
  csv.commit();  // every row whole, also when the run failed part way
  mot.commit();
  return stats;
}

std::vector<TorqueAngleRow> writeTorqueAngleCsv(const ArmModel& model,
                                                const TorqueAngleRange& range,
                                                const std::string& path) {
  std::vector<std::string> cols{"angle_deg"};
  for (const ArmMuscle& m : model.muscles) {
    for (const char* c : {"_F_N", "_moment_arm_m", "_torque_N_m"})
      cols.push_back(m.id + c);
  }
  cols.insert(cols.end(), {"flexor_torque_N_m", "extensor_torque_N_m"});
  CsvFile csv(path, cols);
  const std::vector<TorqueAngleRow> rows =
      torqueAngle(model, range.from_deg, range.to_deg, range.step_deg);
  for (const TorqueAngleRow& r : rows) {
    std::vector<double> v{r.angle_deg};
    for (std::size_t i = 0; i < r.force_N.size(); ++i)
      v.insert(v.end(), {r.force_N[i], r.moment_arm_m[i], r.torque_N_m[i]});
    v.insert(v.end(), {r.flexor_torque_N_m, r.extensor_torque_N_m});
    csv.row(v);
  }
  csv.commit();
  return rows;
}

CalibrationResult writeCalibratedModel(const std::string& model_path,
                                       double target_peak_deg,
                                       const std::string& out_path) {
  nlohmann::json file = readJsonFile(model_path);
  const ArmModel model = armModelFromJson(file, model_path);
  const double lo = model.elbow.range_min_rad * kDegPerRad;
  const double hi = model.elbow.range_max_rad * kDegPerRad;
  if (!(target_peak_deg >= lo && target_peak_deg <= hi)) {
    throw outOfRange("calibration", "target_peak_deg", target_peak_deg,
                     "[" + formatNumber(lo) + ", " + formatNumber(hi) +
                         "] deg (the elbow's range in " + model.name + ")");
  }
  OutputFile out(out_path);  // checked before the calibration runs
  const CalibrationResult r = calibratePathOffsets(model, target_peak_deg);
  for (std::size_t i = 0; i < model.muscles.size(); ++i)
    file["muscles"][i]["path_length_offset_m"] = r.model.muscles[i].path_length_offset_m;
  file["provenance"]["calibration_angle_deg"] = {{"flexor", r.theta_c_flexor_deg},
                                                 {"extensor", r.theta_c_extensor_deg}};
  file["provenance"]["torque_peak_deg"] = {{"flexor", r.peak_flexor_deg},
                                           {"extensor", r.peak_extensor_deg}};
  out.stream() << file.dump(1) << "\n";
  out.commit();
  return r;
}

}  // namespace ehtm
