#include "multibody/model_path.h"

#include "common/input_error.h"

namespace ehtm {

ModelPath::ModelPath(const SimbodyModel& model, int muscle)
    : model_(model), muscle_(model.model().muscles.at(static_cast<std::size_t>(muscle))) {
  int moving = 0;
  for (const ModelPathPoint& p : muscle_.points) {
    bodies_.push_back(model_.body(p.body).getMobilizedBodyIndex());
    moving += p.kind == PathPointKind::kMoving ? 3 : 0;
  }
  if (static_cast<int>(muscle_.points.size()) > PathGeometry::kMaxForces ||
      moving > PathGeometry::kMaxMobilityForces)
    throw InputError(model_.model().source + ": muscle '" + muscle_.name + "': at most " +
                     std::to_string(PathGeometry::kMaxForces) +
                     " path points, of which " +
                     std::to_string(PathGeometry::kMaxMobilityForces / 3) + " moving");
}

std::vector<ModelPath::Point> ModelPath::activePoints(const SimTK::State& s) const {
  std::vector<Point> out;
  for (std::size_t i = 0; i < muscle_.points.size(); ++i) {
    const ModelPathPoint& p = muscle_.points[i];
    SimTK::Vec3 station(p.location_m[0], p.location_m[1], p.location_m[2]);
    if (p.kind == PathPointKind::kConditional) {
      const double q = model_.coordinate(s, p.coordinate);
      if (q < p.range_min || q > p.range_max) continue;
    } else if (p.kind == PathPointKind::kMoving) {
      for (int d = 0; d < 3; ++d)
        station[d] = p.moving[d]->value(model_.coordinate(s, p.moving_coordinates[d]));
    }
    out.push_back({bodies_[i], station, &p});
  }
  return out;
}

SimTK::Vec3 ModelPath::inGround(const SimTK::State& s, const Point& p) const {
  return model_.matter().getMobilizedBody(p.body).findStationLocationInGround(s,
                                                                              p.station);
}

double ModelPath::lengtheningSpeed(const SimTK::State& s) const {
  const std::vector<Point> points = activePoints(s);
  std::vector<SimTK::Vec3> x, v;
  for (const Point& p : points) {
    const SimTK::MobilizedBody& b = model_.matter().getMobilizedBody(p.body);
    x.push_back(b.findStationLocationInGround(s, p.station));
    SimTK::Vec3 vp = b.findStationVelocityInGround(s, p.station);
    if (p.source->kind == PathPointKind::kMoving) {  // the station's own motion
      for (int d = 0; d < 3; ++d) {
        const int c = p.source->moving_coordinates[d];
        const double rate =
            p.source->moving[d]->derivative(model_.coordinate(s, c)) * model_.speed(s, c);
        vp += b.getBodyRotation(s) * (rate * SimTK::Vec3(d == 0, d == 1, d == 2));
      }
    }
    v.push_back(vp);
  }
  double ldot = 0;
  for (std::size_t k = 0; k + 1 < x.size(); ++k) {
    const SimTK::Vec3 d = x[k + 1] - x[k];
    const double n = d.norm();
    if (n > 0) ldot += ~(d / n) * (v[k + 1] - v[k]);
  }
  return ldot;
}

PathGeometry ModelPath::geometry(const SimTK::State& s) const {
  const std::vector<Point> points = activePoints(s);
  std::vector<SimTK::Vec3> x;
  for (const Point& p : points) x.push_back(inGround(s, p));
  std::vector<SimTK::Vec3> u(points.size() + 1, SimTK::Vec3(0));  // u[k + 1]: segment k
  PathGeometry g;
  for (std::size_t k = 0; k + 1 < x.size(); ++k) {
    const SimTK::Vec3 d = x[k + 1] - x[k];
    const double n = d.norm();
    g.length += n;
    if (n > 0) u[k + 1] = d / n;
  }
  for (std::size_t k = 0; k < points.size(); ++k) {
    const SimTK::Vec3 F =
        u[k + 1] - u[k];  // per newton: along the next, against the last
    const SimTK::MobilizedBody& b = model_.matter().getMobilizedBody(points[k].body);
    if (points[k].body != SimTK::GroundIndex)
      g.addForce(points[k].body, x[k] - b.getBodyOriginLocation(s), F);
    if (points[k].source->kind != PathPointKind::kMoving) continue;
    const SimTK::Vec3 F_B = ~b.getBodyRotation(s) * F;
    for (int d = 0; d < 3; ++d) {
      const int c = points[k].source->moving_coordinates[d];
      g.addMobilityForce(
          model_.uIndex(s, c),
          F_B[d] * points[k].source->moving[d]->derivative(model_.coordinate(s, c)));
    }
  }
  return g;
}

}  // namespace ehtm
