#include "multibody/osim_export.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/input_error.h"
#include "model/osim_writer.h"
#include "multibody/model_geometry.h"

namespace ehtm {

namespace {

// Postures along each free coordinate's range, the others at their defaults.
std::vector<std::vector<double>> samplePostures(const MultibodyModel& model) {
  std::vector<double> base;
  for (const Coordinate& c : model.coordinates) base.push_back(c.default_value);
  std::vector<std::vector<double>> out;
  for (int c : freeCoordinates(model)) {
    const Coordinate& k = model.coordinates[static_cast<std::size_t>(c)];
    for (int i = 0; i < kExportSamples; ++i) {
      std::vector<double> q = base;
      q[static_cast<std::size_t>(c)] =
          k.range_min + (k.range_max - k.range_min) * i / (kExportSamples - 1);
      out.push_back(q);
    }
  }
  return out;
}

// The l_MTU columns of a geometry table, per posture.
std::vector<std::vector<double>> lengths(const MultibodyModel& model,
                                         const std::vector<std::vector<double>>& q) {
  const GeometryTable t = modelGeometry(model, q);
  std::vector<std::size_t> columns;
  for (std::size_t c = 0; c < t.columns.size(); ++c)
    if (t.columns[c].size() > 8 &&
        t.columns[c].compare(t.columns[c].size() - 8, 8, "_l_MTU_m") == 0)
      columns.push_back(c);
  std::vector<std::vector<double>> out;
  for (const std::vector<double>& row : t.rows) {
    out.emplace_back();
    for (std::size_t c : columns) out.back().push_back(row[c]);
  }
  return out;
}

double largestDifference(const std::vector<std::vector<double>>& a,
                         const std::vector<std::vector<double>>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < a[i].size(); ++j)
      d = std::max(d, std::fabs(a[i][j] - b[i][j]));
  return d;
}

}  // namespace

OsimExport osimExportModel(const MultibodyModel& model) {
  OsimExport out{model, {}};
  const std::vector<std::vector<double>> q = samplePostures(model);
  const std::vector<std::vector<double>> reference = lengths(model, q);
  for (std::size_t w = 0; w < model.wrap_objects.size(); ++w) {
    const WrapObject& o = model.wrap_objects[w];
    if (o.kind != WrapKind::kCylinder || o.sense == WrapSense::kShorter ||
        o.quadrant != WrapQuadrant::kAll)
      continue;
    double best = std::numeric_limits<double>::infinity();
    WrapQuadrant chosen = WrapQuadrant::kAll;
    for (WrapQuadrant candidate : {WrapQuadrant::kPlusX, WrapQuadrant::kMinusX,
                                   WrapQuadrant::kPlusY, WrapQuadrant::kMinusY}) {
      MultibodyModel trial = out.model;
      trial.wrap_objects[w].sense = WrapSense::kShorter;
      trial.wrap_objects[w].quadrant = candidate;
      const double d = largestDifference(reference, lengths(trial, q));
      if (d < best) {
        best = d;
        chosen = candidate;
      }
    }
    WrapObject& x = out.model.wrap_objects[w];
    x.sense = WrapSense::kShorter;
    x.quadrant = chosen;
    if (!(best <= kExportLengthTolerance_m))
      throw InputError("export osim: cylinder '" + o.name + "' of " + model.source +
                       ": no OpenSim quadrant keeps its fixed sense (the best, " +
                       osimQuadrantName(x) + ", changes a length by " +
                       formatNumber(best) + " m)");
    out.notes.push_back("cylinder '" + o.name + "': quadrant " + osimQuadrantName(x) +
                        " for its fixed sense (lengths within " + formatNumber(best) +
                        " m at " + std::to_string(q.size()) + " postures)");
  }
  return out;
}

OsimExport exportOsim(const MultibodyModel& model,
                      const std::vector<MuscleParameters>& muscles,
                      const std::string& path) {
  OsimExport out = osimExportModel(model);
  writeOsimModel(out.model, muscles, path);
  return out;
}

}  // namespace ehtm
