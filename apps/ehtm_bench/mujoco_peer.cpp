// ehtm_bench_mujoco: ehtm-arm beside MuJoCo on the same elbow, timed in one
// run, MuJoCo on two models of it (below, and Holzbaur et al.'s geometry:
// models/mujoco/holzbaur2005_elbow.xml). A benchmark, not a test, and not a
// dependency of the product: it is built only where libmujoco-dev is
// installed (scripts/bench.sh installs it).
//
// The MuJoCo model is generated from our arm model file: the forearm's mass,
// centre of mass and inertia, gravity, the elbow's axis and range, each
// muscle's path through the same points (a spatial tendon), the triceps over
// the same cylinder (MuJoCo's cylinder wrap, its side picked by a side site
// on our wrap's sense), and one MuJoCo muscle per muscle with the paper's
// F_max (Table 5). Both arms are driven by the same open-loop stimulations:
// those of our alpha run from the study's equilibria (MuJoCo's ctrl).
//
// What differs, so that the ratio is read fairly: MuJoCo's muscle has a rigid
// tendon (no SEE, no serial damper: no fibre state), first-order activation
// (time constants 10/40 ms; ours: Hatze's, Table 1), its own force-length and
// force-velocity curves scaled to the tendon's length range, and a joint
// limit as a soft constraint instead of our linear stop. It integrates with a
// fixed 1 ms step and no error control; ours adapts its step to the default
// accuracy and runs the richer muscle with its controller inside. So the
// program also measures each engine's angle error against its own converged
// run and prints our ratios at equal accuracy beside the 1 ms ones.
//
// Usage: ehtm_bench_mujoco [--eps FILE]   (run from the repository root)

#include <mujoco/mujoco.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "arm/arm_system.h"
#include "bench_support.h"
#include "common/units.h"
#include "experiment/kistemaker_study.h"
#include "experiment/reach_study.h"
#include "multibody/model_file.h"
#include "multibody/model_run.h"
#include "multibody/simbody_model.h"
#include "optimise/model_equilibrium.h"

namespace {

using namespace ehtm;  // no Eigen in this file

std::string vec(const Vec3d& v) {
  std::ostringstream o;
  o.precision(17);
  o << v[0] << ' ' << v[1] << ' ' << v[2];
  return o.str();
}

Vec3d sub(const Vec3d& a, const Vec3d& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
double dot(const Vec3d& a, const Vec3d& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
Vec3d cross(const Vec3d& a, const Vec3d& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
          a[0] * b[1] - a[1] * b[0]};
}
Vec3d scaled(const Vec3d& a, double s) {
  return {a[0] * s, a[1] * s, a[2] * s};
}
Vec3d add(const Vec3d& a, const Vec3d& b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}

// p rotated by angle about the axis through `centre` (Rodrigues).
Vec3d rotated(const Vec3d& p, const Vec3d& centre, const Vec3d& axis, double angle) {
  const Vec3d r = sub(p, centre);
  const Vec3d out =
      add(add(scaled(r, std::cos(angle)), scaled(cross(axis, r), std::sin(angle))),
          scaled(axis, dot(axis, r) * (1 - std::cos(angle))));
  return add(out, centre);
}

// A point beside the cylinder on the side our wrap takes at mid-range: the
// middle of the arc from the segment's upper-arm end to its forearm end, in
// the wrap's sense about the axis (the shorter arc for kShorter).
Vec3d sideSite(const ArmModel& model, const ArmMuscle& m, std::size_t crossing) {
  const CylinderSpec& c = *m.wrap_cylinder;
  const double mid = 0.5 * (model.elbow.range_min_rad + model.elbow.range_max_rad);
  const Vec3d p = m.path[crossing].p_m;
  const Vec3d q =
      rotated(m.path[crossing + 1].p_m, model.elbow.location_m, model.elbow.axis, mid);
  Vec3d e1 = sub(p, c.center_m);
  e1 = sub(e1, scaled(c.axis, dot(e1, c.axis)));
  e1 = scaled(e1, 1.0 / std::sqrt(dot(e1, e1)));
  const Vec3d e2 = cross(c.axis, e1);
  const Vec3d dq = sub(q, c.center_m);
  double arc = std::atan2(dot(dq, e2), dot(dq, e1));  // from p, counter-clockwise
  if (c.sense == WrapSense::kPositive && arc < 0) arc += 2 * M_PI;
  if (c.sense == WrapSense::kNegative && arc > 0) arc -= 2 * M_PI;
  const double a = 0.5 * arc;
  return add(c.center_m, scaled(add(scaled(e1, std::cos(a)), scaled(e2, std::sin(a))),
                                2 * c.radius_m));
}

// The MJCF of the arm (see the file's comment).
std::string mjcf(const ArmModel& model) {
  const ElbowJoint& e = model.elbow;
  const ForearmSegment& f = model.forearm;
  std::ostringstream x;
  x.precision(17);
  x << "<mujoco model=\"" << model.name << "\">\n<compiler angle=\"radian\"/>\n"
    << "<option timestep=\"0.001\" gravity=\"" << vec(model.gravity_m_s2)
    << "\"/>\n<worldbody>\n";
  std::ostringstream forearm_sites, tendons, actuators;
  forearm_sites.precision(17);
  for (const ArmMuscle& m : model.muscles) {
    tendons << "<spatial name=\"" << m.id << "\">\n";
    for (std::size_t i = 0; i < m.path.size(); ++i) {
      const std::string site = m.id + "_" + std::to_string(i);
      std::ostringstream& where =
          m.path[i].body == ArmBody::kUpperArm ? x : forearm_sites;
      where << "<site name=\"" << site << "\" pos=\"" << vec(m.path[i].p_m) << "\"/>\n";
      tendons << "<site site=\"" << site << "\"/>\n";
      const bool crossing = i + 1 < m.path.size() && m.path[i].body != m.path[i + 1].body;
      if (crossing && m.wrap_cylinder) {
        const CylinderSpec& c = *m.wrap_cylinder;
        x << "<geom name=\"" << m.id << "_cylinder\" type=\"cylinder\" pos=\""
          << vec(c.center_m) << "\" zaxis=\"" << vec(c.axis) << "\" size=\"" << c.radius_m
          << " 0.05\" contype=\"0\" conaffinity=\"0\"/>\n<site name=\"" << m.id
          << "_side\" pos=\"" << vec(sideSite(model, m, i)) << "\"/>\n";
        tendons << "<geom geom=\"" << m.id << "_cylinder\" sidesite=\"" << m.id
                << "_side\"/>\n";
      }
    }
    tendons << "</spatial>\n";
    // The length range is set from the tendon's kinematics after loading.
    actuators << "<muscle name=\"" << m.id << "\" tendon=\"" << m.id << "\" force=\""
              << m.params.F_max << "\" lengthrange=\"0.1 0.2\" ctrllimited=\"true\" "
              << "ctrlrange=\"0 1\"/>\n";
  }
  const auto& I = f.inertia_about_com_kg_m2;
  x << "<body name=\"forearm\">\n<joint name=\"elbow\" type=\"hinge\" pos=\""
    << vec(e.location_m) << "\" axis=\"" << vec(e.axis) << "\" limited=\"true\" range=\""
    << e.range_min_rad << ' ' << e.range_max_rad << "\" damping=\""
    << e.damping_N_m_s_per_rad << "\"/>\n<inertial pos=\"" << vec(f.com_m) << "\" mass=\""
    << f.mass_kg << "\" fullinertia=\"" << I[0][0] << ' ' << I[1][1] << ' ' << I[2][2]
    << ' ' << I[0][1] << ' ' << I[0][2] << ' ' << I[1][2] << "\"/>\n"
    << forearm_sites.str() << "</body>\n</worldbody>\n<tendon>\n"
    << tendons.str() << "</tendon>\n<actuator>\n"
    << actuators.str() << "</actuator>\n</mujoco>\n";
  return x.str();
}

struct MujocoArm {
  mjModel* m{nullptr};
  mjData* d{nullptr};
  ~MujocoArm() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
};

// A model from its MJCF text, through MuJoCo's virtual file system.
mjModel* loadXml(const std::string& xml) {
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "model.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("MuJoCo: cannot make the model file in memory");
  const int index = mj_findFileVFS(vfs.get(), name);
  std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs->filedata[index]));
  char error[1000] = "";
  mjModel* m = mj_loadXML(name, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (!m) throw std::runtime_error(std::string("MuJoCo: ") + error);
  return m;
}

// Sets each muscle's length range to its tendon's over the elbow's range.
void setLengthRanges(const ArmModel& model, MujocoArm* arm) {
  const int n = arm->m->nu;
  std::vector<double> lo(static_cast<std::size_t>(n), 1e9), hi(lo.size(), -1e9);
  for (int k = 0; k <= 150; ++k) {
    arm->d->qpos[0] = model.elbow.range_min_rad +
                      (model.elbow.range_max_rad - model.elbow.range_min_rad) * k / 150.0;
    mj_fwdPosition(arm->m, arm->d);
    for (int i = 0; i < n; ++i) {
      const double l = arm->d->ten_length[arm->m->actuator_trnid[2 * i]];
      lo[static_cast<std::size_t>(i)] = std::min(lo[static_cast<std::size_t>(i)], l);
      hi[static_cast<std::size_t>(i)] = std::max(hi[static_cast<std::size_t>(i)], l);
    }
  }
  for (int i = 0; i < n; ++i) {
    arm->m->actuator_lengthrange[2 * i] = lo[static_cast<std::size_t>(i)];
    arm->m->actuator_lengthrange[2 * i + 1] = hi[static_cast<std::size_t>(i)];
  }
}

// The two elbows MuJoCo runs: the one generated from our arm file (the
// file's comment), and Holzbaur et al.'s own geometry as MJCF
// (models/mujoco/holzbaur2005_elbow.xml, scripts/make_holzbaur_mjcf.py:
// fixed via points only, the triceps without its cylinder, MoBL-ARMS's
// forearm), with the elbow range and length ranges of our arm.
enum class MujocoElbow { kGenerated, kHolzbaur };
constexpr const char* kHolzbaurMjcf = "models/mujoco/holzbaur2005_elbow.xml";

void load(const ArmModel& model, MujocoElbow elbow, int integrator, MujocoArm* arm) {
  if (elbow == MujocoElbow::kGenerated) {
    arm->m = loadXml(mjcf(model));
  } else {
    char error[1000] = "";
    arm->m = mj_loadXML(kHolzbaurMjcf, nullptr, error, sizeof error);
    if (!arm->m)
      throw std::runtime_error(std::string("MuJoCo: ") + kHolzbaurMjcf + ": " + error);
  }
  arm->m->opt.integrator = integrator;
  arm->d = mj_makeData(arm->m);
  setLengthRanges(model, arm);
}

// Repetitions of every timed run, ours and MuJoCo's; the tables show the
// medians (this shared machine's bursts of load move a single run by up to
// a factor of two).
constexpr int kRepetitions = 15;

struct MujocoRun {
  double wall_s{};
  double end_angle_deg{};
  long steps{};
  std::vector<double> angle_deg;  ///< every kOutputStep_s from the start
};

// The grid on which runs are compared [s] (the protocol's output step).
constexpr double kOutputStep_s = 0.01;

// The protocol's open-loop stimulations for `end_time_s` at MuJoCo's fixed
// step `dt_s` (a divisor of kOutputStep_s), each actuator driven by our
// muscle of its name; `reps` timed repetitions.
MujocoRun runMujoco(const ArmModel& model, MujocoElbow elbow, const ArmSetup& alpha,
                    double start_angle_rad, double end_time_s, int integrator,
                    double dt_s = 1e-3, int reps = kRepetitions) {
  MujocoArm arm;
  load(model, elbow, integrator, &arm);
  arm.m->opt.timestep = dt_s;
  const long per_output = std::lround(kOutputStep_s / dt_s);
  std::vector<std::size_t> ours;
  for (int i = 0; i < arm.m->nu; ++i) {
    const std::string name = mj_id2name(arm.m, mjOBJ_ACTUATOR, i);
    std::size_t k = 0;
    while (k < model.muscles.size() && model.muscles[k].id != name) ++k;
    if (k == model.muscles.size())
      throw std::runtime_error("MuJoCo actuator " + name +
                               " is none of the arm's muscles");
    ours.push_back(k);
  }
  std::vector<double> best;
  MujocoRun run;
  for (int rep = 0; rep < reps; ++rep) {
    mj_resetData(arm.m, arm.d);
    arm.d->qpos[0] = start_angle_rad;
    for (int i = 0; i < arm.m->nu; ++i)
      arm.d->act[i] =
          alpha.controllers[ours[static_cast<std::size_t>(i)]].stim_open.value(-1);
    run.angle_deg.assign(1, start_angle_rad / kRadPerDeg);
    const auto t0 = std::chrono::steady_clock::now();
    long steps = 0;
    while (arm.d->time < end_time_s - 1e-9) {
      for (int i = 0; i < arm.m->nu; ++i)
        arm.d->ctrl[i] =
            alpha.controllers[ours[static_cast<std::size_t>(i)]].stim_open.value(
                arm.d->time);
      mj_step(arm.m, arm.d);
      if (++steps % per_output == 0) run.angle_deg.push_back(arm.d->qpos[0] / kRadPerDeg);
    }
    best.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    run.steps = steps;
    run.end_angle_deg = arm.d->qpos[0] / kRadPerDeg;
  }
  run.wall_s = bench::median(best);
  return run;
}

// The largest |a_i - b_i| of two runs sampled on the same grid.
double largestGridDifference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    d = std::max(d, std::fabs(a[i] - b[i]));
  return d;
}

// The largest angle error [deg] of our run against rk_merson 1e-9 on the
// output grid (the accuracy benchmark's measure).
double ourAngleError(const ArmModel& model, const EquilibriumSet& eps,
                     ControllerType type, const KistemakerProtocol& p,
                     const KistemakerRun& run) {
  KistemakerProtocol tight = p;
  tight.integrator = {IntegratorKind::kRungeKuttaMerson, 1e-9};
  const KistemakerRun ref = runKistemaker(model, eps, type, tight, {});
  return bench::largestDifference(run.angle_deg, ref.angle_deg).value;
}

// MuJoCo's own accuracy on its model: Euler and RK4 at steps of 1 ms / 2^k
// against RK4 at 1/128 ms (which RK4 at 1/64 ms meets to the printed
// difference), so that the ratio can also be read at equal accuracy.
struct MujocoStepRun {
  int integrator;
  double dt_s, wall_s, error_deg;
};
struct MujocoAccuracy {
  double reference_check_deg{};
  std::vector<MujocoStepRun> runs;
};

MujocoAccuracy mujocoAccuracy(const ArmModel& model, MujocoElbow elbow,
                              const ArmSetup& alpha, double start, double end_time_s) {
  const auto run = [&](int integrator, double dt, int reps) {
    return runMujoco(model, elbow, alpha, start, end_time_s, integrator, dt, reps);
  };
  MujocoAccuracy a;
  const MujocoRun ref = run(mjINT_RK4, 1e-3 / 128, 1);
  a.reference_check_deg =
      largestGridDifference(run(mjINT_RK4, 1e-3 / 64, 1).angle_deg, ref.angle_deg);
  for (int integrator : {mjINT_EULER, mjINT_RK4}) {
    for (int k = 0; k <= (integrator == mjINT_EULER ? 6 : 2); ++k) {
      const double dt = 1e-3 / (1 << k);
      const MujocoRun r = run(integrator, dt, k < 3 ? 7 : 3);
      a.runs.push_back(
          {integrator, dt, r.wall_s, largestGridDifference(r.angle_deg, ref.angle_deg)});
    }
  }
  return a;
}

// The first (longest-step, fastest) run of `integrator` whose error is at most
// `error_deg`; nullptr if none is.
const MujocoStepRun* firstWithin(const MujocoAccuracy& a, int integrator,
                                 double error_deg) {
  for (const MujocoStepRun& r : a.runs)
    if (r.integrator == integrator && r.error_deg <= error_deg) return &r;
  return nullptr;
}

// Arm26 beside MuJoCo (issue 23): the chain generated from the read model's
// Simbody system (each body's frame at q = 0 in its parent's, each pin a
// hinge about its mobilizer's axis), each path point a site, each muscle a
// spatial tendon through them with MuJoCo's wrapping where it has the
// object: a cylinder as a cylinder geom, a sphere as a sphere; an
// ellipsoid, which MuJoCo cannot wrap over, as a sphere of its mean
// semi-axis. A quadrant becomes a side site on its side; a wrap whose range
// is the whole path goes on the segment that passes nearest its centre at
// the start posture, and a segment keeps only its nearest wrap (MuJoCo
// takes one between two sites: TRIlong loses one of its three). One MuJoCo muscle per
// muscle with F_max, its length range its tendon's over the postures (widened by a
// tenth), driven by the total STIM our hybrid run gave each muscle, every 1 ms.
struct ModelChain {
  std::string xml;
  std::vector<int> coordinate_qpos;  ///< per free model coordinate: its hinge's qpos
};

std::string vec3(const SimTK::Vec3& v) {
  std::ostringstream o;
  o.precision(17);
  o << v[0] << ' ' << v[1] << ' ' << v[2];
  return o.str();
}

std::string quat(const SimTK::Rotation& R) {
  const SimTK::Quaternion q = R.convertRotationToQuaternion();
  std::ostringstream o;
  o.precision(17);
  o << q[0] << ' ' << q[1] << ' ' << q[2] << ' ' << q[3];
  return o.str();
}

ModelChain chainMjcf(const ModelFile& file, const SimbodyModel& system,
                     const SimTK::State& start) {
  const MultibodyModel& model = file.model;
  const SimTK::SimbodyMatterSubsystem& matter = system.matter();
  const std::size_t n = static_cast<std::size_t>(matter.getNumBodies());
  std::vector<std::string> inside(n);
  const auto bodyOf = [&](const std::string& name) {
    return static_cast<std::size_t>(system.body(name).getMobilizedBodyIndex());
  };
  std::ostringstream o;
  o.precision(17);
  const auto flush = [&o](std::string& to) {
    to += o.str();
    o.str("");
  };
  for (const WrapObject& w : model.wrap_objects) {
    const SimTK::Transform X = frameTransform(w.frame);
    const bool cylinder = w.kind == WrapKind::kCylinder;
    const double r = w.kind == WrapKind::kEllipsoid
                         ? (w.dimensions_m[0] + w.dimensions_m[1] + w.dimensions_m[2]) / 3
                         : w.radius_m;
    o << "<geom name=\"" << w.name << "\" type=\"" << (cylinder ? "cylinder" : "sphere")
      << "\" pos=\"" << vec3(X.p()) << "\" quat=\"" << quat(X.R()) << "\" size=\"" << r;
    if (cylinder) o << ' ' << 0.5 * w.length_m;
    o << "\" contype=\"0\" conaffinity=\"0\" mass=\"0\"/>\n";
    if (w.quadrant != WrapQuadrant::kAll) {
      SimTK::Vec3 side(0);
      const int q = static_cast<int>(w.quadrant);  // +x, -x, +y, -y, +z, -z: 1..6
      side[(q - 1) / 2] = (q % 2 == 1 ? 2.0 : -2.0) * r;
      o << "<site name=\"" << w.name << "_side\" pos=\"" << vec3(X * side) << "\"/>\n";
    }
    flush(inside[bodyOf(w.frame.body)]);
  }
  std::ostringstream tendons, actuators;
  tendons.precision(17);
  actuators.precision(17);
  for (std::size_t m = 0; m < model.muscles.size(); ++m) {
    const ModelMuscle& mu = model.muscles[m];
    std::vector<SimTK::Vec3> at;  // the points in ground at the start posture
    for (std::size_t k = 0; k < mu.points.size(); ++k) {
      const ModelPathPoint& pt = mu.points[k];
      if (pt.kind != PathPointKind::kFixed)
        throw std::runtime_error("the MuJoCo peer takes fixed path points only (" +
                                 mu.name + ")");
      const SimTK::Vec3 p(pt.location_m[0], pt.location_m[1], pt.location_m[2]);
      o << "<site name=\"" << mu.name << '_' << k << "\" pos=\"" << vec3(p) << "\"/>\n";
      flush(inside[bodyOf(pt.body)]);
      at.push_back(system.body(pt.body).findStationLocationInGround(start, p));
    }
    // MuJoCo takes one wrap between two sites: a segment keeps its nearest.
    std::vector<const WrapObject*> on(mu.points.size(), nullptr);
    std::vector<double> nearest(mu.points.size(), 1e300);
    for (const PathWrap& w : mu.wraps) {
      const WrapObject& obj = model.wrap_objects[static_cast<std::size_t>(w.wrap_object)];
      const SimTK::Vec3 c =
          system.body(obj.frame.body)
              .findStationLocationInGround(start, frameTransform(obj.frame).p());
      const int first = w.range_begin > 0 ? w.range_begin - 1 : 0;
      const int last =
          w.range_end > 0 ? w.range_end - 1 : static_cast<int>(at.size()) - 1;
      double best = 1e300;
      int segment = first;
      for (int k = first; k < last; ++k) {
        const SimTK::Vec3 a = at[static_cast<std::size_t>(k)];
        const SimTK::Vec3 b = at[static_cast<std::size_t>(k) + 1];
        const double s = std::clamp(~(c - a) * (b - a) / (b - a).normSqr(), 0.0, 1.0);
        const double d = (a + s * (b - a) - c).norm();
        if (d < best) {
          best = d;
          segment = k;
        }
      }
      if (best < nearest[static_cast<std::size_t>(segment)]) {
        nearest[static_cast<std::size_t>(segment)] = best;
        on[static_cast<std::size_t>(segment)] = &obj;
      }
    }
    tendons << "<spatial name=\"" << mu.name << "\">\n";
    for (std::size_t k = 0; k < mu.points.size(); ++k) {
      tendons << "<site site=\"" << mu.name << '_' << k << "\"/>\n";
      if (k + 1 == mu.points.size()) continue;
      if (const WrapObject* w = on[k]) {
        tendons << "<geom geom=\"" << w->name << '"';
        if (w->quadrant != WrapQuadrant::kAll)
          tendons << " sidesite=\"" << w->name << "_side\"";
        tendons << "/>\n";
      }
    }
    tendons << "</spatial>\n";
    actuators << "<muscle name=\"" << mu.name << "\" tendon=\"" << mu.name
              << "\" force=\"" << file.muscles[m].F_max
              << "\" lengthrange=\"0.1 0.2\" ctrllimited=\"true\" ctrlrange=\"0 1\"/>\n";
  }
  // The bodies: each at its frame at q = 0 in its parent's, with its hinge.
  ModelChain chain;
  std::vector<int> parent(n, -1), qpos_of(n, -1);
  std::vector<std::string> head(n);
  int qpos = 0;
  for (SimTK::MobilizedBodyIndex b(1); b < matter.getNumBodies(); ++b) {
    const SimTK::MobilizedBody& mobod = matter.getMobilizedBody(b);
    parent[b] = static_cast<int>(mobod.getParentMobilizedBody().getMobilizedBodyIndex());
    const SimTK::Transform X_BM = mobod.getDefaultOutboardFrame();
    const SimTK::Transform X_PB = mobod.getDefaultInboardFrame() * ~X_BM;
    o << "<body name=\"b" << b << "\" pos=\"" << vec3(X_PB.p()) << "\" quat=\""
      << quat(X_PB.R()) << "\">\n";
    if (mobod.getNumU(start) == 1) {
      o << "<joint type=\"hinge\" pos=\"" << vec3(X_BM.p()) << "\" axis=\""
        << vec3(X_BM.R().z()) << "\"/>\n";
      qpos_of[b] = qpos++;
    } else if (mobod.getNumU(start) != 0) {
      throw std::runtime_error("the MuJoCo peer takes pins and welds only");
    }
    for (const Body& mb : model.bodies) {
      if (bodyOf(mb.name) != static_cast<std::size_t>(b) || !(mb.mass_kg > 0)) continue;
      const auto& I = mb.inertia_kg_m2;
      o << "<inertial pos=\"" << mb.com_m[0] << ' ' << mb.com_m[1] << ' ' << mb.com_m[2]
        << "\" mass=\"" << mb.mass_kg << "\" fullinertia=\"" << I[0] << ' ' << I[1] << ' '
        << I[2] << ' ' << I[3] << ' ' << I[4] << ' ' << I[5] << "\"/>\n";
    }
    flush(head[b]);
  }
  std::function<std::string(std::size_t)> tree = [&](std::size_t b) {
    std::string x = inside[b];
    for (std::size_t c = 1; c < n; ++c)
      if (parent[c] == static_cast<int>(b)) x += head[c] + tree(c) + "</body>\n";
    return x;
  };
  o << "<mujoco model=\"" << model.name << "\">\n<compiler angle=\"radian\"/>\n"
    << "<option timestep=\"0.001\" integrator=\"Euler\" gravity=\""
    << model.gravity_m_s2[0] << ' ' << model.gravity_m_s2[1] << ' '
    << model.gravity_m_s2[2] << "\"/>\n<worldbody>\n"
    << tree(0) << "</worldbody>\n<tendon>\n"
    << tendons.str() << "</tendon>\n<actuator>\n"
    << actuators.str() << "</actuator>\n</mujoco>\n";
  chain.xml = o.str();
  for (int c : freeCoordinates(model)) {
    int found = -1;  // the hinge whose q the coordinate moves
    for (SimTK::MobilizedBodyIndex b(1); b < matter.getNumBodies(); ++b) {
      if (qpos_of[b] < 0) continue;
      SimTK::State s = start;
      const double before =
          matter.getMobilizedBody(b).getOneQ(s, SimTK::MobilizerQIndex(0));
      system.setCoordinate(s, c, system.coordinate(s, c) + 0.1);
      if (matter.getMobilizedBody(b).getOneQ(s, SimTK::MobilizerQIndex(0)) != before)
        found = qpos_of[b];
    }
    if (found < 0)
      throw std::runtime_error("the MuJoCo peer: a coordinate without a hinge");
    chain.coordinate_qpos.push_back(found);
  }
  return chain;
}

void runArm26Peer() {
  const ModelFile file = readModelFile("models/opensim/arm26.osim");
  ReachProtocol p = readReachProtocol("experiments/arm26/reach.json");
  SearchOptions search = p.optimisation;
  search.quiet = true;
  const EquilibriumSet eps =
      findModelEquilibria(file.model, file.muscles, p.postures, search).eps;
  p.switch_times_s = {0.0, 1.5};
  p.end_time_s = 3.0;
  const ModelProtocol run = reachRunProtocol(
      file.model, eps, ControllerRow(ControllerType::kHybridKistemaker), p);
  const std::vector<std::string> columns = modelRunColumns(file.model);
  std::vector<std::size_t> stim;
  for (const ModelMuscle& m : file.model.muscles)
    stim.push_back(static_cast<std::size_t>(
        std::find(columns.begin(), columns.end(), m.name + "_stim") - columns.begin()));
  std::vector<std::vector<double>> rows;
  runModel(file.model, file.muscles, run,
           [&](const std::vector<double>& r) { rows.push_back(r); });
  std::vector<double> walls;
  SimulationStats stats;
  ModelProtocol quiet = run;
  quiet.dt_out_s = run.duration_s;
  for (int rep = 0; rep < 5; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    stats = runModel(file.model, file.muscles, quiet, [](const std::vector<double>&) {});
    walls.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  const double ours = bench::median(walls);

  const SimbodyModel system(file.model);
  SimTK::State start = system.defaultState();
  system.setPosture(start, run.start_posture);
  system.system().realize(start, SimTK::Stage::Position);
  const ModelChain chain = chainMjcf(file, system, start);
  MujocoArm arm;
  arm.m = loadXml(chain.xml);
  arm.d = mj_makeData(arm.m);
  const std::vector<int> free = freeCoordinates(file.model);
  const auto place = [&](const std::vector<double>& q) {
    for (std::size_t i = 0; i < free.size(); ++i)
      arm.d->qpos[chain.coordinate_qpos[i]] = q[static_cast<std::size_t>(free[i])];
  };
  std::vector<double> lo(file.muscles.size(), 1e9), hi(file.muscles.size(), -1e9);
  for (const NamedPosture& posture : p.postures) {
    place(modelPosture(file.model, posture, "reach"));
    mj_fwdPosition(arm.m, arm.d);
    for (std::size_t i = 0; i < file.muscles.size(); ++i) {
      lo[i] = std::min(lo[i], arm.d->ten_length[i]);
      hi[i] = std::max(hi[i], arm.d->ten_length[i]);
    }
  }
  for (std::size_t i = 0; i < file.muscles.size(); ++i) {
    const double margin = 0.1 * (hi[i] - lo[i]);
    arm.m->actuator_lengthrange[2 * i] = lo[i] - margin;
    arm.m->actuator_lengthrange[2 * i + 1] = hi[i] + margin;
  }
  walls.clear();
  double shoulder = 0, elbow = 0;
  for (int rep = 0; rep < kRepetitions; ++rep) {
    mj_resetData(arm.m, arm.d);
    place(run.start_posture);
    for (int i = 0; i < arm.m->nu; ++i)
      arm.d->act[i] = rows.front()[stim[static_cast<std::size_t>(i)]];
    const auto t0 = std::chrono::steady_clock::now();
    std::size_t k = 0;
    while (arm.d->time < run.duration_s - 1e-9) {
      while (k + 1 < rows.size() && rows[k + 1][0] <= arm.d->time + 1e-12) ++k;
      for (int i = 0; i < arm.m->nu; ++i)
        arm.d->ctrl[i] = rows[k][stim[static_cast<std::size_t>(i)]];
      mj_step(arm.m, arm.d);
    }
    walls.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    shoulder = arm.d->qpos[chain.coordinate_qpos[0]] / kRadPerDeg;
    elbow = arm.d->qpos[chain.coordinate_qpos[1]] / kRadPerDeg;
  }
  const double mujoco = bench::median(walls);
  std::printf(
      "\nArm26 reaching beside MuJoCo %s (3 s, hybrid_kistemaker; MuJoCo: the same chain "
      "generated from the read model, Euler 1 ms, driven by our run's STIM; median of "
      "%d)\n\n| case | ehtm-arm | steps | realizations | real-time factor | MuJoCo Euler "
      "| "
      "ratio |\n|---|---|---|---|---|---|---|\n"
      "| Arm26, dormand_prince %g, one output row | %.2f ms | %ld | %ld | %.0fx | %.2f "
      "ms | "
      "%.2f |\n",
      mj_versionString(), kRepetitions, stats.accuracy, 1e3 * ours, stats.steps,
      stats.realizations, run.duration_s / ours, 1e3 * mujoco, ours / mujoco);
  std::printf(
      "\nEnd posture at 3 s: ehtm-arm shoulder %.2f / elbow %.2f deg; MuJoCo %.2f / %.2f "
      "deg (MuJoCo's rigid-tendon muscle, a sphere for each ellipsoid: not equal)\n",
      rows.back()[1], rows.back()[3], shoulder, elbow);
}

// One of our runs at the default integrator: its time, its largest angle
// error against rk_merson 1e-9, and issue 25's accuracy target for it.
struct OurDefault {
  const char* label;
  double wall_s, error_deg, target_deg;
};

// The ratios at equal accuracy: each of our default runs against MuJoCo's
// fastest fixed-step run (Euler or RK4, 1 ms / 2^k) whose error against its
// own converged run is within our run's accuracy target, on each model.
void printEqualAccuracy(const ArmModel& model, const ArmSetup& alpha, double start,
                        double end_time_s, const std::vector<OurDefault>& ours) {
  const MujocoElbow elbows[] = {MujocoElbow::kGenerated, MujocoElbow::kHolzbaur};
  const char* names[] = {"generated", "Holzbaur"};
  MujocoAccuracy acc[2];
  std::printf(
      "\nAccuracy of each run: the largest angle error on the 10 ms grid against the "
      "same model's converged run (MuJoCo: RK4 at 1/128 ms; ehtm-arm: rk_merson 1e-9), "
      "alpha stimulations for MuJoCo\n\n| MuJoCo model | integrator | step | error (deg) "
      "| wall time |\n|---|---|---|---|---|\n");
  for (int m = 0; m < 2; ++m) {
    acc[m] = mujocoAccuracy(model, elbows[m], alpha, start, end_time_s);
    for (const MujocoStepRun& r : acc[m].runs)
      std::printf("| %s | %s | 1/%ld ms | %.3g | %.2f ms |\n", names[m],
                  r.integrator == mjINT_EULER ? "Euler" : "RK4",
                  std::lround(1e-3 / r.dt_s), r.error_deg, 1e3 * r.wall_s);
    std::printf("| %s | RK4 1/64 ms against the reference | | %.2g | |\n", names[m],
                acc[m].reference_check_deg);
  }
  std::printf(
      "\nehtm-arm's default runs at equal accuracy: each against MuJoCo's fastest run "
      "above whose error is within the run's accuracy target\n\n| ehtm-arm case | error "
      "(deg) | target (deg) | ehtm-arm | MuJoCo, generated | ratio | MuJoCo, Holzbaur | "
      "ratio |\n|---|---|---|---|---|---|---|---|\n");
  for (const OurDefault& o : ours) {
    std::printf("| %s | %.2g | %g | %.2f ms", o.label, o.error_deg, o.target_deg,
                1e3 * o.wall_s);
    for (const MujocoAccuracy& a : acc) {
      const MujocoStepRun* e = firstWithin(a, mjINT_EULER, o.target_deg);
      const MujocoStepRun* r = firstWithin(a, mjINT_RK4, o.target_deg);
      const MujocoStepRun* best = !e ? r : !r ? e : (e->wall_s < r->wall_s ? e : r);
      if (best)
        std::printf(" | %s 1/%ld ms, %.2f ms | %.2f",
                    best->integrator == mjINT_EULER ? "Euler" : "RK4",
                    std::lround(1e-3 / best->dt_s), 1e3 * best->wall_s,
                    o.wall_s / best->wall_s);
      else
        std::printf(" | none within %g deg | ", o.target_deg);
    }
    std::printf(" |\n");
  }
}

int runPeers(const std::string& eps_path) {
  const ArmModel female = readArmModel("models/viva_female_arm.json");
  const KistemakerProtocol protocol =
      readKistemakerProtocol("experiments/kistemaker2006/protocol.json");
  const EquilibriumSet eps = bench::benchEquilibria(protocol, female, eps_path);
  const ArmSetup alpha = kistemakerSetup(female, eps, ControllerType::kAlpha, protocol);
  const double start = protocol.start_angle_deg * kRadPerDeg;
  struct Peer {
    const char* label;
    MujocoRun euler, rk4;
  };
  const Peer peers[] = {
      {"generated from our arm file (paths, the triceps' cylinder)",
       runMujoco(female, MujocoElbow::kGenerated, alpha, start, protocol.end_time_s,
                 mjINT_EULER),
       runMujoco(female, MujocoElbow::kGenerated, alpha, start, protocol.end_time_s,
                 mjINT_RK4)},
      {"Holzbaur et al.'s geometry (models/mujoco/holzbaur2005_elbow.xml)",
       runMujoco(female, MujocoElbow::kHolzbaur, alpha, start, protocol.end_time_s,
                 mjINT_EULER),
       runMujoco(female, MujocoElbow::kHolzbaur, alpha, start, protocol.end_time_s,
                 mjINT_RK4)},
  };
  std::printf(
      "\nMuJoCo %s on the elbow, two models (%g s Kistemaker protocol, the female "
      "arm's alpha stimulations, fixed 1 ms step; median of %d)\n\n| MuJoCo model | "
      "Euler | RK4 | end angle, Euler |\n|---|---|---|---|\n",
      mj_versionString(), protocol.end_time_s, kRepetitions);
  for (const Peer& peer : peers)
    std::printf("| %s | %.2f ms | %.2f ms | %.2f deg |\n", peer.label,
                1e3 * peer.euler.wall_s, 1e3 * peer.rk4.wall_s, peer.euler.end_angle_deg);
  const double generated = peers[0].euler.wall_s, holzbaur = peers[1].euler.wall_s;

  std::printf(
      "\nehtm-arm beside them (the ratios are to MuJoCo's Euler time on each model; "
      "issue 25's targets: at most 0.25 without delay, 0.5 with a 25 ms delay)\n\n"
      "| ehtm-arm case | integrator | ehtm-arm | steps | realizations | ratio, generated "
      "| ratio, Holzbaur |\n|---|---|---|---|---|---|---|\n");
  struct Case {
    const char* label;
    ControllerType type;
    double delay_s;
  };
  std::vector<OurDefault> defaults;
  for (IntegratorKind kind :
       {IntegratorKind::kRungeKuttaMerson, IntegratorKind::kRosenbrockW,
        IntegratorKind::kDormandPrince}) {
    for (const Case& c :
         {Case{"alpha", ControllerType::kAlpha, 0.0},
          Case{"hybrid (Kistemaker)", ControllerType::kHybridKistemaker, 0.0},
          Case{"hybrid (Kistemaker), 25 ms delay", ControllerType::kHybridKistemaker,
               0.025}}) {
      KistemakerProtocol p = protocol;
      p.delay_s = c.delay_s;
      p.integrator.kind = kind;
      double wall = 0;
      const KistemakerRun run =
          bench::timedKistemaker(female, eps, c.type, p, &wall, kRepetitions);
      std::printf("| %s | %s %g | %.2f ms | %ld | %ld | %.2f | %.2f |\n", c.label,
                  integratorName(kind), run.stats.accuracy, 1e3 * wall, run.stats.steps,
                  run.stats.realizations, wall / generated, wall / holzbaur);
      if (kind == IntegratorSettings{}.kind)
        defaults.push_back({c.label, wall, ourAngleError(female, eps, c.type, p, run),
                            c.delay_s > 0 ? 0.02 : 0.01});
    }
  }
  printEqualAccuracy(female, alpha, start, protocol.end_time_s, defaults);
  double wall = 0;
  const KistemakerRun ours = bench::timedKistemaker(female, eps, ControllerType::kAlpha,
                                                    protocol, &wall, kRepetitions);
  std::printf(
      "\nEnd angle of the alpha run at %g s: ehtm-arm %.2f deg; MuJoCo Euler %.2f deg "
      "(generated), %.2f deg (Holzbaur) (%ld steps each; different muscles and "
      "forearms, so not equal)\n",
      protocol.end_time_s, ours.angle_deg.value.back(), peers[0].euler.end_angle_deg,
      peers[1].euler.end_angle_deg, peers[0].euler.steps);
  runArm26Peer();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "ehtm_bench_mujoco: ehtm-arm and MuJoCo on the same elbow, timed side by side. "
      "Run from the repository root."};
  std::string eps_path;
  app.add_option(
      "--eps", eps_path,
      "the female arm's equilibria (eps.json) instead of optimising them first");
  CLI11_PARSE(app, argc, argv);
  try {
    return runPeers(eps_path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ehtm_bench_mujoco: %s\n", e.what());
    return 2;
  }
}
