#pragma once
// `ehtm geometry`: each muscle's length and moment arms over postures of a
// read model. A posture gives every coordinate a value (radians or metres,
// OpenSim's units); the table repeats them, then has <muscle>_l_MTU_m and
// <muscle>_r_<coordinate>_m for each coordinate the muscle crosses, the
// moment arm with OpenSim's sign r = -dl_MTU/dq, from the path's virtual
// work (a unit tension's generalized force), the other coordinates held.
//
// A muscle crosses the coordinates of the joints between the bodies its
// path touches (points and wrap objects), and those its moving and
// conditional points follow.

#include <string>
#include <utility>
#include <vector>

#include "model/multibody_model.h"

namespace ehtm {

struct GeometryTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
};

/// The values a posture may give a coordinate: its range if the model clamps
/// it (OpenSim's `clamped`), else any value up to kMaxUnclampedPosture in
/// size (as OpenSim's analyses evaluate an unclamped coordinate anywhere,
/// e.g. an inverse kinematics result past the range), and what that means.
inline constexpr double kMaxUnclampedPosture = 1e3;  ///< [rad or m]
std::pair<double, double> postureRange(const Coordinate& c);
std::string postureRangeText(const Coordinate& c);

/// For each muscle, the coordinates it crosses (indices, ascending).
std::vector<std::vector<int>> crossedCoordinates(const MultibodyModel& model);

/// `postures`: per row, a value per model coordinate [rad or m]. InputError
/// naming the row and coordinate for a value outside postureRange.
GeometryTable modelGeometry(const MultibodyModel& model,
                            const std::vector<std::vector<double>>& postures);

/// POSTURES.csv: a header of coordinate names (any subset of the model's;
/// the others at their default), a row per posture, at most kMaxPostures.
/// InputError naming the file, the row and the column.
std::vector<std::vector<double>> readPostures(const std::string& path,
                                              const MultibodyModel& model);
inline constexpr std::size_t kMaxPostures = 100000;

/// modelGeometry of readPostures into a CSV file.
void writeGeometryCsv(const MultibodyModel& model, const std::string& postures_path,
                      const std::string& out_path);

}  // namespace ehtm
