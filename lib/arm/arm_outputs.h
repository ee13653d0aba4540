#pragma once
// The arm's output files, as `ehtm simulate`, `ehtm torque-angle` and
// `ehtm calibrate` write them (and code can): each is opened before any work
// (an unwritable path is an InputError naming it), written under a temporary
// name and renamed when complete.

#include <string>
#include <vector>

#include "arm/arm_model.h"
#include "arm/arm_protocol.h"
#include "arm/calibration.h"
#include "arm/torque_angle.h"
#include "common/time_series.h"
#include "sim/run_simulation.h"

namespace ehtm {

/// The CSV columns of simulateArmCsv: t [s], angle_deg, omega_deg_s and, per
/// muscle (prefixed with its id), control/muscle_columns.h's muscleColumns().
std::vector<std::string> armRunColumns(const ArmModel& model);

struct ArmRun {
  TimeSeries series;  ///< armRunColumns(), one row per output time
  SimulationStats stats;
};

/// Simulates the protocol and keeps every output row (those up to a failure
/// when the run fails: the stats say when and why).
ArmRun simulateArm(const ArmModel& model, const ArmProtocol& protocol);

/// Simulates the protocol and writes every output row, and the elbow's
/// angle as OpenSim's motion file beside it (common/motion_file.h: run.csv ->
/// run.mot, the coordinate "elbow"); a run that fails keeps the rows up to
/// then (the stats say when and why).
SimulationStats simulateArmCsv(const ArmModel& model, const ArmProtocol& protocol,
                               const std::string& path);

/// The torque-angle relation over [from, to] in steps [deg], as CSV: angle_deg,
/// per muscle F_N, moment_arm_m, torque_N_m, then the flexor and extensor
/// sums [N m]. Returns the rows.
std::vector<TorqueAngleRow> writeTorqueAngleCsv(const ArmModel& model,
                                                const TorqueAngleRange& range,
                                                const std::string& path);

/// The model file at `model_path` with each muscle's path_length_offset_m
/// calibrated (calibration.h) and the calibration recorded in "provenance".
/// InputError if the target lies outside the elbow's range.
CalibrationResult writeCalibratedModel(const std::string& model_path,
                                       double target_peak_deg,
                                       const std::string& out_path);

}  // namespace ehtm
