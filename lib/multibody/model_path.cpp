#include "multibody/model_path.h"

#include <algorithm>

#include "common/input_error.h"
#include "model/wrap_surface.h"

namespace ehtm {

ModelPath::ModelPath(const SimbodyModel& model, int muscle)
    : model_(model), muscle_(model.model().muscles.at(static_cast<std::size_t>(muscle))) {
  // A force acts at each point off the ground, a wrap's two tangent points
  // included: at most PathGeometry's fixed number.
  int moving = 0, forces = 0;
  for (const ModelPathPoint& p : muscle_.points) {
    bodies_.push_back(model_.body(p.body).getMobilizedBodyIndex());
    moving += p.kind == PathPointKind::kMoving ? 3 : 0;
    forces += bodies_.back() != SimTK::GroundIndex;
  }
  const int n_points = static_cast<int>(muscle_.points.size());
  for (const PathWrap& w : muscle_.wraps) {
    const WrapObject& o =
        model_.model().wrap_objects.at(static_cast<std::size_t>(w.wrap_object));
    wraps_.push_back({&o, model_.body(o.frame.body).getMobilizedBodyIndex(),
                      frameTransform(o.frame), w.range_begin < 1 ? 0 : w.range_begin - 1,
                      w.range_end < 1 ? n_points - 1 : w.range_end - 1});
    forces += wraps_.back().body != SimTK::GroundIndex ? 2 : 0;
  }
  if (forces > PathGeometry::kMaxForces || moving > PathGeometry::kMaxMobilityForces)
    throw InputError(model_.model().source + ": muscle '" + muscle_.name + "': at most " +
                     std::to_string(PathGeometry::kMaxForces) +
                     " path points and tangent points (two per wrap) off the ground, of "
                     "which " +
                     std::to_string(PathGeometry::kMaxMobilityForces / 3) + " moving");
}

class ModelPath::Frames {
 public:
  Frames(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::State& s)
      : matter_(matter),
        s_(s),
        X_(static_cast<std::size_t>(matter.getNumBodies()), nullptr) {}
  const SimTK::Transform& operator()(SimTK::MobilizedBodyIndex b) {
    const SimTK::Transform*& X = X_[static_cast<std::size_t>(static_cast<int>(b))];
    if (!X) X = &matter_.getMobilizedBody(b).getBodyTransform(s_);
    return *X;
  }

 private:
  const SimTK::SimbodyMatterSubsystem& matter_;
  const SimTK::State& s_;
  std::vector<const SimTK::Transform*> X_;
};

std::vector<ModelPath::Point> ModelPath::activePoints(const SimTK::State& s,
                                                      Frames& X) const {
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
    const SimTK::Vec3 x = X(bodies_[i]) * station;
    out.push_back({bodies_[i], station, &p, static_cast<int>(i), x});
  }
  return out;
}

namespace {

Eigen::Vector3d eigen(const SimTK::Vec3& v) {
  return {v[0], v[1], v[2]};
}
SimTK::Vec3 simtk(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

template <class P>
bool isArc(const P& a, const P& b) {
  return a.wrap >= 0 && a.wrap == b.wrap;
}

}  // namespace

std::optional<double> ModelPath::tryWrap(Frames& X, int w, const Point& a, const Point& b,
                                         Point& t1, Point& t2) const {
  const Wrap& wrap = wraps_[static_cast<std::size_t>(w)];
  const SimTK::Transform X_GW = X(wrap.body) * wrap.X_BW;
  const SurfaceWrap r =
      wrapOverSurface(*wrap.object, eigen(~X_GW * a.x), eigen(~X_GW * b.x));
  if (!r.wrapped) return std::nullopt;
  t1 = {wrap.body, wrap.X_BW * simtk(r.t1), nullptr, -1, X_GW * simtk(r.t1), w, r.arc_m,
        r.geodesic};
  t2 = {wrap.body, wrap.X_BW * simtk(r.t2), nullptr, -1, X_GW * simtk(r.t2), w, 0.0,
        r.geodesic};
  return r.length_m - (b.x - a.x).norm();
}

void ModelPath::applyWraps(Frames& X, std::vector<Point>& path) const {
  if (wraps_.empty()) return;
  const int passes = wraps_.size() > 1 ? 32 : 1;
  double last_length = SimTK::Infinity;
  for (int pass = 0; pass < passes; ++pass) {
    for (int w = 0; w < static_cast<int>(wraps_.size()); ++w) {
      path.erase(std::remove_if(path.begin(), path.end(),
                                [w](const Point& p) { return p.wrap == w; }),
                 path.end());
      const Wrap& wrap = wraps_[static_cast<std::size_t>(w)];
      std::ptrdiff_t begin = -1, end = -1;
      for (std::size_t k = 0; k < path.size(); ++k) {
        if (path[k].index < wrap.first || path[k].index > wrap.last) continue;
        if (begin < 0) begin = static_cast<std::ptrdiff_t>(k);
        end = static_cast<std::ptrdiff_t>(k);
      }
      double best = SimTK::Infinity;
      std::ptrdiff_t at = -1;
      Point best1, best2;
      for (std::ptrdiff_t k = begin; k >= 0 && k < end; ++k) {
        const Point &a = path[static_cast<std::size_t>(k)],
                    &b = path[static_cast<std::size_t>(k + 1)];
        if (isArc(a, b)) continue;  // another wrap's arc
        Point t1, t2;
        const std::optional<double> added = tryWrap(X, w, a, b, t1, t2);
        if (added && *added < best) {
          best = *added;
          at = k;
          best1 = t1;
          best2 = t2;
        }
      }
      if (at >= 0) path.insert(path.begin() + at + 1, {best1, best2});
    }
    double length = 0;
    for (std::size_t k = 0; k + 1 < path.size(); ++k)
      length += isArc(path[k], path[k + 1]) ? path[k].arc_m
                                            : (path[k + 1].x - path[k].x).norm();
    if (std::abs(length - last_length) < 1e-12) break;
    last_length = length;
  }
}

double ModelPath::speed(const SimTK::State& s, const PathGeometry& g) const {
  double power = 0;
  SimTK::MobilizedBodyIndex last;  // forces come grouped by body: look each up once
  SimTK::SpatialVec V;
  for (int i = 0; i < g.n_forces; ++i) {
    if (!last.isValid() || g.body[i] != last) {
      last = g.body[i];
      V = model_.matter().getMobilizedBody(last).getBodyVelocity(s);
    }
    power += ~g.unit_force[i] * (V[1] + V[0] % g.r_G[i]);
  }
  for (int i = 0; i < g.n_mobility; ++i)
    power += g.unit_mobility_force[i] * s.getU()[g.u_index[i]];
  return -power;
}

PathGeometry ModelPath::geometry(const SimTK::State& s) const {
  Frames X(model_.matter(), s);
  std::vector<Point> points = activePoints(s, X);
  applyWraps(X, points);
  const std::size_t n = points.size();
  std::vector<SimTK::Vec3> u(n + 1, SimTK::Vec3(0));  // u[k + 1]: segment k (0 on an arc)
  std::vector<SimTK::Vec3> at(n);                     // where each point's force acts
  PathGeometry g;
  g.length = muscle_.path_length_offset_m;
  for (std::size_t k = 0; k < n; ++k) at[k] = points[k].x;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    if (isArc(points[k], points[k + 1])) {
      g.length += points[k].arc_m;
      continue;
    }
    const SimTK::Vec3 d = points[k + 1].x - points[k].x;
    const double norm = d.norm();
    g.length += norm;
    if (norm > 0) u[k + 1] = d / norm;
  }
  // Off the geodesic, the ends of a wrap are pulled by the wrapped length's
  // gradient, and the object takes the opposite forces where the ends are.
  for (std::size_t k = 1; k + 2 < n; ++k) {
    if (!isArc(points[k], points[k + 1]) || points[k].geodesic) continue;
    const Wrap& wrap = wraps_[static_cast<std::size_t>(points[k].wrap)];
    const SimTK::Transform X_GW = X(wrap.body) * wrap.X_BW;
    const Eigen::Vector3d P = eigen(~X_GW * points[k - 1].x),
                          S = eigen(~X_GW * points[k + 2].x);
    const WrapObject& o = *wrap.object;
    // Within the wrap's plane the gradient is the free segments' direction;
    // along its normal, a central difference of the length.
    const SurfaceWrap base = wrapOverSurface(o, P, S);
    const Eigen::Vector3d n = base.normal;
    const double h =
        1e-4 * std::max({o.dimensions_m[0], o.dimensions_m[1], o.dimensions_m[2]});
    const auto length = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& s) {
      return wrapOverSurface(o, p, s).length_m;
    };
    const Eigen::Vector3d g_P =
        (P - base.t1).normalized() +
        n * (length(P + h * n, S) - length(P - h * n, S)) / (2 * h);
    const Eigen::Vector3d g_S =
        (S - base.t2).normalized() +
        n * (length(P, S + h * n) - length(P, S - h * n)) / (2 * h);
    u[k] = -(X_GW.R() * simtk(g_P));
    u[k + 2] = X_GW.R() * simtk(g_S);
    at[k] = points[k - 1].x;
    at[k + 1] = points[k + 2].x;
  }
  for (std::size_t k = 0; k < n; ++k) {
    const SimTK::Vec3 F =
        u[k + 1] - u[k];  // per newton: along the next, against the last
    if (points[k].body != SimTK::GroundIndex)
      g.addForce(points[k].body, at[k] - X(points[k].body).p(), F);
    if (points[k].source == nullptr || points[k].source->kind != PathPointKind::kMoving)
      continue;
    const SimTK::Vec3 F_B = ~X(points[k].body).R() * F;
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
