#include "multibody/model_path.h"

namespace ehtm {

ModelPath::ModelPath(const SimbodyModel& model, int muscle)
    : model_(model), muscle_(model.model().muscles.at(static_cast<std::size_t>(muscle))) {
  for (const ModelPathPoint& p : muscle_.points)
    bodies_.push_back(model_.body(p.body).getMobilizedBodyIndex());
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

double ModelPath::length(const SimTK::State& s) const {
  const std::vector<Point> points = activePoints(s);
  double l = 0;
  for (std::size_t k = 0; k + 1 < points.size(); ++k)
    l += (inGround(s, points[k + 1]) - inGround(s, points[k])).norm();
  return l;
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

void ModelPath::applyTension(const SimTK::State& s, double tension,
                             SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                             SimTK::Vector& mobility_forces) const {
  const std::vector<Point> points = activePoints(s);
  std::vector<SimTK::Vec3> x;
  for (const Point& p : points) x.push_back(inGround(s, p));
  std::vector<SimTK::Vec3> u(points.size() + 1, SimTK::Vec3(0));  // u[k + 1]: segment k
  for (std::size_t k = 0; k + 1 < x.size(); ++k) {
    const SimTK::Vec3 d = x[k + 1] - x[k];
    const double n = d.norm();
    if (n > 0) u[k + 1] = d / n;
  }
  for (std::size_t k = 0; k < points.size(); ++k) {
    const SimTK::Vec3 F =
        tension * (u[k + 1] - u[k]);  // along the next, against the last
    const SimTK::MobilizedBody& b = model_.matter().getMobilizedBody(points[k].body);
    b.applyForceToBodyPoint(s, points[k].station, F, body_forces);
    if (points[k].source->kind != PathPointKind::kMoving) continue;
    const SimTK::Vec3 F_B = ~b.getBodyRotation(s) * F;
    for (int d = 0; d < 3; ++d) {
      const int c = points[k].source->moving_coordinates[d];
      model_.addCoordinateForce(
          s, c, F_B[d] * points[k].source->moving[d]->derivative(model_.coordinate(s, c)),
          mobility_forces);
    }
  }
}

}  // namespace ehtm
