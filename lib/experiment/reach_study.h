#pragma once
// The reach study (`ehtm reach`, ehtm.Model.reach): a read model moves
// between postures under each row's controllers (experiment/reach_protocol.h).
//  1. The postures' equilibria (optimise/model_equilibrium.h), or a given
//     equilibrium file of the model.
//  2. Each row runs from rest at the first posture: at every switch its
//     muscles' commands move to the next posture's equilibrium (STIM and
//     lambda targets) in the row's command form, as in the Kistemaker study.
//  3. Every free coordinate is scored against its minimum-jerk reference:
//     its mean squared error (and their mean over the coordinates), its peak
//     speed on each step, the settling time of each step (every free
//     coordinate inside settling_band_deg of its target from then to the
//     step's end) and the hold error of each step (the largest distance of
//     any free coordinate from its target over the step's last
//     kReachHoldWindow_s).
// Rows run in parallel, one Simbody system each; results do not depend on
// the thread count.
//
// Written to the output folder: eps.json, reference.csv (t_s and each free
// coordinate's reference), <row>.csv with <row>.mot (the run, as `ehtm
// simulate --model` writes it), table.md, table.csv and report.html (the
// table and each coordinate's trajectories beside the reference).

#include <optional>
#include <string>
#include <vector>

#include "experiment/reach_protocol.h"
#include "experiment/scores.h"
#include "multibody/model_file.h"
#include "multibody/model_protocol.h"
#include "sim/run_simulation.h"

namespace ehtm {

inline constexpr double kReachHoldWindow_s = 0.2;

struct ReachOptions {
  std::string out_dir;  ///< empty: nothing written
  int threads{2};
  bool quiet{false};
  /// Equilibria to use instead of optimising (a model's file of the
  /// protocol's postures).
  std::optional<EquilibriumSet> equilibria;
};

struct ReachRowScore {
  std::vector<double> mse_deg2;                       ///< per free coordinate
  double combined_mse_deg2{0};                        ///< their mean
  std::vector<std::vector<double>> peak_speed_deg_s;  ///< [coordinate][step]
  std::vector<double> settling_time_s;                ///< per step; NaN: not settled
  std::vector<double> hold_error_deg;                 ///< per step
};

struct ReachRowResult {
  ControllerRow row;
  std::vector<Signal> coordinate_deg, speed_deg_s;  ///< per free coordinate
  ReachRowScore score;
  SimulationStats stats;
};

struct ReachResult {
  std::string model;
  std::vector<std::string> coordinates;  ///< the free coordinates' names
  EquilibriumSet eps;
  double equilibria_wall_s{0};                                  ///< 0 when given
  std::vector<Signal> reference_deg;                            ///< per free coordinate
  std::vector<std::vector<double>> reference_peak_speed_deg_s;  ///< [coordinate][step]
  std::vector<ReachRowResult> rows;
  double wall_time_s{0};
  std::string markdown;  ///< table.md
};

/// A row's run of the model: its start posture and its muscles' controllers.
/// InputError if `eps` lacks a posture of the protocol or a row's gains name
/// a muscle the model lacks.
ModelProtocol reachRunProtocol(const MultibodyModel& model, const EquilibriumSet& eps,
                               const ControllerRow& row, const ReachProtocol& p);

/// InputError for a posture the model refuses (modelPosture); SimulationError
/// if no equilibrium is found or a run fails (after every file is written).
ReachResult runReachStudy(const ModelFile& model, const ReachProtocol& p,
                          const ReachOptions& o);

/// One column of the table per score, in order: name (table.csv), title
/// (table.md) and each row's value.
struct ReachColumn {
  std::string name, title;
};
std::vector<ReachColumn> reachColumns(const ReachResult& r);
std::vector<double> reachValues(const ReachResult& r, const ReachRowScore& s);

}  // namespace ehtm
