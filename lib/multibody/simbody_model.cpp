#include "multibody/simbody_model.h"

#include <algorithm>
#include <optional>

#include "common/input_error.h"

namespace ehtm {

namespace {

SimTK::Vec3 vec(const Vec3& v) {
  return {v[0], v[1], v[2]};
}

// A CoordinateFunction of the mobilizer's coordinate as Simbody's Function:
// no argument for a constant axis, one for a coordinate's.
class AxisFunction final : public SimTK::Function {
 public:
  AxisFunction(CoordinateFunction f, int arguments)
      : f_(std::move(f)), arguments_(arguments) {}
  SimTK::Real calcValue(const SimTK::Vector& x) const override {
    return f_.value(arguments_ ? x[0] : 0.0);
  }
  SimTK::Real calcDerivative(const SimTK::Array_<int>& components,
                             const SimTK::Vector& x) const override {
    if (arguments_ == 0) return 0.0;
    if (components.size() == 1) return f_.derivative(x[0]);
    if (components.size() == 2) return f_.secondDerivative(x[0]);
    return 0.0;  // the cubics' third derivative is not needed by Simbody's mobilizers
  }
  int getArgumentSize() const override { return arguments_; }
  int getMaxDerivativeOrder() const override { return 2; }

 private:
  CoordinateFunction f_;
  int arguments_;
};

// g(q_dependent, q_independent) = q_dependent - f(q_independent), held at 0.
class CouplerFunction final : public SimTK::Function {
 public:
  explicit CouplerFunction(CoordinateFunction f) : f_(std::move(f)) {}
  SimTK::Real calcValue(const SimTK::Vector& x) const override {
    return x[0] - f_.value(x[1]);
  }
  SimTK::Real calcDerivative(const SimTK::Array_<int>& c,
                             const SimTK::Vector& x) const override {
    if (c.size() == 1) return c[0] == 0 ? 1.0 : -f_.derivative(x[1]);
    if (c.size() == 2 && c[0] == 1 && c[1] == 1) return -f_.secondDerivative(x[1]);
    return 0.0;
  }
  int getArgumentSize() const override { return 2; }
  int getMaxDerivativeOrder() const override { return 2; }

 private:
  CoordinateFunction f_;
};

SimTK::Body::Rigid rigidBody(const Body& b) {
  const auto& I = b.inertia_kg_m2;
  const SimTK::Inertia about_com(I[0], I[1], I[2], I[3], I[4], I[5]);
  const SimTK::Vec3 com = vec(b.com_m);
  return SimTK::Body::Rigid(SimTK::MassProperties(
      b.mass_kg, com, about_com.shiftFromMassCenter(com, b.mass_kg)));
}

// A custom joint's translation where its translations do not move.
SimTK::Vec3 constantTranslation(const Joint& j) {
  SimTK::Vec3 p(0);
  for (int k = 3; k < 6; ++k)
    p += j.transform[k].function.value(0.0) * vec(j.transform[k].axis);
  return p;
}

// A custom joint without coordinates is a fixed transform X_FM.
SimTK::Transform constantTransform(const Joint& j) {
  SimTK::Rotation R(j.transform[0].function.value(0.0),
                    SimTK::UnitVec3(vec(j.transform[0].axis)));
  for (int k = 1; k < 3; ++k) {
    const TransformAxis& a = j.transform[k];
    R = R * SimTK::Rotation(a.function.value(0.0), SimTK::UnitVec3(vec(a.axis)));
  }
  return {R, constantTranslation(j)};
}

// A custom joint that is a pin: one coordinate, turning the child by q
// itself about one rotation axis, the other rotations zero and the
// translations constant. Its rotation axis's index, or none.
std::optional<int> pinAxis(const Joint& j) {
  if (j.kind != JointKind::kCustom || j.coordinates.size() != 1) return std::nullopt;
  std::optional<int> axis;
  for (int k = 0; k < 6; ++k) {
    const TransformAxis& a = j.transform[k];
    if (a.coordinate) {
      const CoordinateFunction& f = a.function;
      if (k >= 3 || axis || f.kind() != CoordinateFunction::Kind::kLinear ||
          f.value(0.0) != 0.0 || f.derivative(0.0) != 1.0)
        return std::nullopt;
      axis = k;
    } else if (k < 3 && a.function.value(0.0) != 0.0) {
      return std::nullopt;
    }
  }
  return axis;
}

}  // namespace

SimTK::Transform frameTransform(const BodyFrame& f) {
  const SimTK::Rotation R(SimTK::BodyRotationSequence, f.orientation_rad[0], SimTK::XAxis,
                          f.orientation_rad[1], SimTK::YAxis, f.orientation_rad[2],
                          SimTK::ZAxis);
  return {R, vec(f.translation_m)};
}

SimbodyModel::SimbodyModel(const MultibodyModel& model)
    : model_(model), matter_(system_), forces_(system_) {
  const std::string& ctx = model_.source.empty() ? model_.name : model_.source;
  SimTK::Force::Gravity(forces_, matter_, vec(model_.gravity_m_s2));
  body_index_.assign(model_.bodies.size(), SimTK::MobilizedBodyIndex());
  slots_.assign(model_.coordinates.size(), CoordinateSlot{});
  std::vector<bool> built(model_.joints.size(), false);
  std::vector<int> joint_of_body(model_.bodies.size(), -1);
  for (std::size_t j = 0; j < model_.joints.size(); ++j) {
    const int child = model_.bodyIndex(model_.joints[j].child.body);
    if (child < 0)
      throw InputError(ctx + ": joint '" + model_.joints[j].name + "': its child '" +
                       model_.joints[j].child.body + "' is no body of the model");
    if (joint_of_body[child] >= 0)
      throw InputError(ctx + ": body '" + model_.bodies[child].name +
                       "' is the child of two "
                       "joints ('" +
                       model_.joints[joint_of_body[child]].name + "' and '" +
                       model_.joints[j].name + "'): loops are not supported");
    joint_of_body[child] = static_cast<int>(j);
  }
  for (std::size_t b = 0; b < model_.bodies.size(); ++b)
    if (joint_of_body[b] < 0)
      throw InputError(ctx + ": body '" + model_.bodies[b].name + "' has no joint");

  const auto parentOf = [&](const Joint& j) -> SimTK::MobilizedBody* {
    if (j.parent.body == kGroundBody) return &matter_.updGround();
    const int p = model_.bodyIndex(j.parent.body);
    if (p < 0 || !body_index_[p].isValid()) return nullptr;
    return &matter_.updMobilizedBody(body_index_[p]);
  };
  // Tree order: each pass builds the joints whose parent is built.
  for (bool progress = true; progress;) {
    progress = false;
    for (std::size_t jn = 0; jn < model_.joints.size(); ++jn) {
      const Joint& j = model_.joints[jn];
      SimTK::MobilizedBody* parent = built[jn] ? nullptr : parentOf(j);
      if (!parent) continue;
      const int child = model_.bodyIndex(j.child.body);
      SimTK::Body::Rigid body;
      try {
        body = rigidBody(model_.bodies[child]);
      } catch (const std::exception& e) {  // Simbody's check of the mass properties
        throw InputError(ctx + ": body '" + model_.bodies[child].name + "': " + e.what());
      }
      const SimTK::Transform X_PF = frameTransform(j.parent),
                             X_BM = frameTransform(j.child);
      SimTK::MobilizedBody mobod;
      if (j.kind == JointKind::kWeld ||
          (j.kind == JointKind::kCustom && j.coordinates.empty())) {
        const SimTK::Transform X_FM =
            j.kind == JointKind::kWeld ? SimTK::Transform() : constantTransform(j);
        mobod = SimTK::MobilizedBody::Weld(*parent, X_PF * X_FM, body, X_BM);
      } else if (j.kind == JointKind::kPin) {
        mobod = SimTK::MobilizedBody::Pin(*parent, X_PF, body, X_BM);
      } else if (const std::optional<int> k = pinAxis(j)) {
        // X_FM = [p, R_a(q)] with R_a(q) = A R_z(q) A^T (A takes z onto the
        // axis a): a Pin between F' = F [p, A] and M' = M A, cheaper than
        // the general mobilizer's functions of the same motion.
        const SimTK::Rotation A(SimTK::UnitVec3(vec(j.transform[*k].axis)), SimTK::ZAxis);
        mobod = SimTK::MobilizedBody::Pin(
            *parent, X_PF * SimTK::Transform(A, constantTranslation(j)), body,
            X_BM * SimTK::Transform(A));
      } else {
        SimTK::Array_<const SimTK::Function*> functions;
        SimTK::Array_<SimTK::Array_<int>> arguments;
        SimTK::Array_<SimTK::Vec3> axes;
        for (const TransformAxis& a : j.transform) {
          SimTK::Array_<int> args;
          if (a.coordinate) {
            const auto at =
                std::find(j.coordinates.begin(), j.coordinates.end(), *a.coordinate);
            args.push_back(static_cast<int>(at - j.coordinates.begin()));
          }
          functions.push_back(
              new AxisFunction(a.function, static_cast<int>(args.size())));
          arguments.push_back(args);
          axes.push_back(vec(a.axis));
        }
        mobod = SimTK::MobilizedBody::FunctionBased(
            *parent, X_PF, body, X_BM, static_cast<int>(j.coordinates.size()), functions,
            arguments, axes);
      }
      body_index_[child] = mobod.getMobilizedBodyIndex();
      for (std::size_t k = 0; k < j.coordinates.size(); ++k)
        slots_[j.coordinates[k]] = {mobod.getMobilizedBodyIndex(),
                                    SimTK::MobilizerQIndex(static_cast<int>(k))};
      built[jn] = true;
      progress = true;
    }
  }
  for (std::size_t jn = 0; jn < model_.joints.size(); ++jn)
    if (!built[jn])
      throw InputError(ctx + ": joint '" + model_.joints[jn].name + "': its parent '" +
                       model_.joints[jn].parent.body +
                       "' is not connected to the ground");

  for (const CoordinateCoupler& c : model_.couplers) {
    SimTK::Array_<SimTK::MobilizedBodyIndex> mobods{slots_[c.dependent].mobod,
                                                    slots_[c.independent].mobod};
    SimTK::Array_<SimTK::MobilizerQIndex> qs{slots_[c.dependent].q,
                                             slots_[c.independent].q};
    SimTK::Constraint::CoordinateCoupler(matter_, new CouplerFunction(c.function), mobods,
                                         qs);
  }
  for (std::size_t c = 0; c < model_.coordinates.size(); ++c) {
    const Coordinate& k = model_.coordinates[c];
    const SimTK::MobilizedBody& mobod = matter_.getMobilizedBody(slots_[c].mobod);
    if (k.stop_stiffness > 0) {
      SimTK::Force::MobilityLinearStop(forces_, mobod, slots_[c].q, k.stop_stiffness,
                                       k.stop_dissipation, k.range_min, k.range_max);
    }
    if (k.damping > 0) {
      SimTK::Force::MobilityLinearDamper(
          forces_, mobod, SimTK::MobilizerUIndex(static_cast<int>(slots_[c].q)),
          k.damping);
    }
  }
  for (std::size_t c = 0; c < model_.coordinates.size(); ++c) {
    if (!model_.coordinates[c].locked) continue;
    SimTK::Constraint::ConstantCoordinate(matter_.updMobilizedBody(slots_[c].mobod),
                                          slots_[c].q,
                                          model_.coordinates[c].default_value);
  }
}

SimTK::State SimbodyModel::defaultState() const {
  // Forces (the muscles) may be added until the first state is asked for.
  if (!system_.systemTopologyHasBeenRealized()) system_.realizeTopology();
  SimTK::State s = system_.getDefaultState();
  for (std::size_t c = 0; c < model_.coordinates.size(); ++c)
    setCoordinate(s, static_cast<int>(c), model_.coordinates[c].default_value);
  if (!model_.couplers.empty()) {
    SimTK::Assembler assembler(system_);
    assembler.setAccuracy(1e-12);
    for (std::size_t c = 0; c < model_.coordinates.size(); ++c) {
      bool dependent = false;
      for (const CoordinateCoupler& k : model_.couplers)
        dependent |= k.dependent == int(c);
      if (!dependent)
        assembler.lockQ(slots_[c].mobod,
                        slots_[c].q);  // the free ones stay where they are
    }
    assembler.assemble(s);
  }
  system_.realize(s, SimTK::Stage::Position);
  return s;
}

double SimbodyModel::coordinate(const SimTK::State& s, int c) const {
  return matter_.getMobilizedBody(slots_[c].mobod).getOneQ(s, slots_[c].q);
}

double SimbodyModel::speed(const SimTK::State& s, int c) const {
  // A FunctionBased mobilizer's u's are its q dots, one per coordinate.
  return matter_.getMobilizedBody(slots_[c].mobod)
      .getOneU(s, SimTK::MobilizerUIndex(static_cast<int>(slots_[c].q)));
}

void SimbodyModel::setCoordinate(SimTK::State& s, int c, double value) const {
  matter_.getMobilizedBody(slots_[c].mobod).setOneQ(s, slots_[c].q, value);
}

void SimbodyModel::setSpeed(SimTK::State& s, int c, double value) const {
  matter_.getMobilizedBody(slots_[c].mobod)
      .setOneU(s, SimTK::MobilizerUIndex(static_cast<int>(slots_[c].q)), value);
}

void SimbodyModel::setPosture(SimTK::State& s, const std::vector<double>& posture) const {
  for (std::size_t c = 0; c < model_.coordinates.size(); ++c)
    setCoordinate(s, static_cast<int>(c), posture.at(c));
  for (const CoordinateCoupler& coupler : model_.couplers)
    setCoordinate(s, coupler.dependent,
                  coupler.function.value(coordinate(s, coupler.independent)));
}

int SimbodyModel::uIndex(const SimTK::State& s, int c) const {
  return static_cast<int>(matter_.getMobilizedBody(slots_[c].mobod).getFirstUIndex(s)) +
         static_cast<int>(slots_[c].q);
}

void SimbodyModel::addCoordinateForce(const SimTK::State& s, int c, double force,
                                      SimTK::Vector& mobility_forces) const {
  matter_.getMobilizedBody(slots_[c].mobod)
      .applyOneMobilityForce(s, SimTK::MobilizerUIndex(static_cast<int>(slots_[c].q)),
                             force, mobility_forces);
}

const SimTK::MobilizedBody& SimbodyModel::body(const std::string& name) const {
  if (name == kGroundBody) return matter_.getGround();
  const int b = model_.bodyIndex(name);
  if (b < 0) throw InputError(model_.name + ": no body named '" + name + "'");
  return matter_.getMobilizedBody(body_index_[b]);
}

}  // namespace ehtm
