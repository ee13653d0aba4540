#include "multibody/model_geometry.h"

#include <algorithm>
#include <set>

#include "common/csv_table.h"
#include "common/field_table.h"
#include "common/input_error.h"
#include "common/output_file.h"
#include "multibody/model_path.h"
#include "multibody/simbody_model.h"

namespace ehtm {

namespace {

// The joints from a body up to the ground, nearest first.
std::vector<int> jointsToGround(const MultibodyModel& model, const std::string& body) {
  std::vector<int> out;
  std::string b = body;
  for (std::size_t guard = 0; b != kGroundBody && guard <= model.joints.size(); ++guard) {
    const auto j = std::find_if(model.joints.begin(), model.joints.end(),
                                [&](const Joint& x) { return x.child.body == b; });
    if (j == model.joints.end()) break;
    out.push_back(static_cast<int>(j - model.joints.begin()));
    b = j->parent.body;
  }
  return out;
}

}  // namespace

std::pair<double, double> postureRange(const Coordinate& c) {
  if (c.clamped) return {c.range_min, c.range_max};
  return {-kMaxUnclampedPosture, kMaxUnclampedPosture};
}

std::string postureRangeText(const Coordinate& c) {
  return c.clamped ? "its range, clamped in the model"
                   : "unclamped in the model: any value up to " +
                         formatNumber(kMaxUnclampedPosture) + " in size";
}

std::vector<std::vector<int>> crossedCoordinates(const MultibodyModel& model) {
  std::vector<std::vector<int>> out;
  for (const ModelMuscle& m : model.muscles) {
    std::set<std::string> bodies;
    std::set<int> coords;
    for (const ModelPathPoint& p : m.points) {
      bodies.insert(p.body);
      if (p.kind == PathPointKind::kConditional) coords.insert(p.coordinate);
      for (int c : p.moving_coordinates)
        if (c >= 0) coords.insert(c);
    }
    for (const PathWrap& w : m.wraps)
      bodies.insert(
          model.wrap_objects[static_cast<std::size_t>(w.wrap_object)].frame.body);
    // The joints between the bodies: those on some body's way to the ground
    // but not on every body's (above the common ancestor).
    std::vector<std::set<int>> chains;
    for (const std::string& b : bodies) {
      const std::vector<int> j = jointsToGround(model, b);
      chains.emplace_back(j.begin(), j.end());
    }
    for (const std::set<int>& chain : chains)
      for (int j : chain) {
        const bool shared =
            std::all_of(chains.begin(), chains.end(),
                        [&](const std::set<int>& c) { return c.count(j) > 0; });
        if (shared) continue;
        for (int c : model.joints[static_cast<std::size_t>(j)].coordinates)
          coords.insert(c);
      }
    std::vector<int> list;
    for (int c : coords)
      if (!model.coordinates[static_cast<std::size_t>(c)].locked) list.push_back(c);
    out.push_back(list);
  }
  return out;
}

GeometryTable modelGeometry(const MultibodyModel& model,
                            const std::vector<std::vector<double>>& postures) {
  const SimbodyModel m(model);
  std::vector<std::unique_ptr<ModelPath>> paths;
  for (std::size_t i = 0; i < model.muscles.size(); ++i)
    paths.push_back(std::make_unique<ModelPath>(m, static_cast<int>(i)));
  const std::vector<std::vector<int>> crossed = crossedCoordinates(model);
  GeometryTable t;
  for (const Coordinate& c : model.coordinates) t.columns.push_back(c.name);
  for (std::size_t i = 0; i < model.muscles.size(); ++i) {
    t.columns.push_back(model.muscles[i].name + "_l_MTU_m");
    for (int c : crossed[i])
      t.columns.push_back(model.muscles[i].name + "_r_" +
                          model.coordinates[static_cast<std::size_t>(c)].name + "_m");
  }
  SimTK::State s = m.defaultState();
  for (std::size_t row = 0; row < postures.size(); ++row) {
    const std::vector<double>& q = postures[row];
    for (std::size_t c = 0; c < model.coordinates.size(); ++c) {
      const Coordinate& k = model.coordinates[c];
      const auto [lo, hi] = postureRange(k);
      if (!(q.at(c) >= lo && q.at(c) <= hi))
        throw outOfRange("posture " + std::to_string(row + 1), k.name, q[c],
                         "[" + formatNumber(lo) + ", " + formatNumber(hi) + "] (" +
                             postureRangeText(k) + " in " + model.source + ")");
      m.setCoordinate(s, static_cast<int>(c), q[c]);
    }
    m.system().realize(s, SimTK::Stage::Position);
    std::vector<double> values = q;
    for (std::size_t i = 0; i < paths.size(); ++i) {
      const PathGeometry g = paths[i]->geometry(s);
      values.push_back(g.length);
      const SimTK::Vector f = paths[i]->unitGeneralizedForces(s, g);
      for (int c : crossed[i]) values.push_back(f[m.uIndex(s, c)]);
    }
    t.rows.push_back(values);
  }
  return t;
}

std::vector<std::vector<double>> readPostures(const std::string& path,
                                              const MultibodyModel& model) {
  const CsvTable csv = readCsvTable(path);
  if (csv.rows.size() > kMaxPostures)
    throw InputError(path + ": " + std::to_string(csv.rows.size()) +
                     " postures, at most " + std::to_string(kMaxPostures));
  std::vector<int> index;
  for (const std::string& name : csv.columns) {
    const int c = model.coordinateIndex(name);
    if (c < 0)
      throw InputError(path + ": column '" + name + "' is not a coordinate of " +
                       model.source);
    if (std::count(csv.columns.begin(), csv.columns.end(), name) > 1)
      throw InputError(path + ": column '" + name + "' appears twice");
    index.push_back(c);
  }
  std::vector<double> defaults;
  for (const Coordinate& c : model.coordinates) defaults.push_back(c.default_value);
  std::vector<std::vector<double>> out;
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    std::vector<double> q = defaults;
    for (std::size_t k = 0; k < index.size(); ++k) {
      const std::string where =
          path + ": row " + std::to_string(r + 1) + ", column '" + csv.columns[k] + "'";
      const double v = parseFiniteNumber(csv.rows[r][k], where);
      const Coordinate& c = model.coordinates[static_cast<std::size_t>(index[k])];
      const auto [lo, hi] = postureRange(c);
      if (!(v >= lo && v <= hi))
        throw outOfRange(path + ": row " + std::to_string(r + 1), csv.columns[k], v,
                         "[" + formatNumber(lo) + ", " + formatNumber(hi) + "] (" +
                             postureRangeText(c) + ")");
      if (c.locked && v != c.default_value)
        throw InputError(where + ": the coordinate is locked at " +
                         formatNumber(c.default_value));
      q[static_cast<std::size_t>(index[k])] = v;
    }
    out.push_back(q);
  }
  return out;
}

void writeGeometryCsv(const MultibodyModel& model, const std::string& postures_path,
                      const std::string& out_path) {
  const GeometryTable t = modelGeometry(model, readPostures(postures_path, model));
  CsvFile csv(out_path, t.columns);
  for (const std::vector<double>& r : t.rows) csv.row(r);
  csv.commit();
}

}  // namespace ehtm
