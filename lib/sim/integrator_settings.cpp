#include "sim/integrator_settings.h"

#include <cmath>
#include <stdexcept>

#include "common/input_error.h"

namespace ehtm {

const EnumNames<IntegratorKind>& integratorNames() {
  static const EnumNames<IntegratorKind> names{
      {"rk_merson", IntegratorKind::kRungeKuttaMerson},
      {"rk3", IntegratorKind::kRungeKutta3},
      {"rk_feldberg", IntegratorKind::kRungeKuttaFeldberg},
      {"cpodes", IntegratorKind::kCPodes},
      {"semi_explicit_euler2", IntegratorKind::kSemiExplicitEuler2},
      {"explicit_euler", IntegratorKind::kExplicitEuler},
      {"rosenbrock_w", IntegratorKind::kRosenbrockW},
      {"dormand_prince", IntegratorKind::kDormandPrince}};
  return names;
}

const char* integratorName(IntegratorKind kind) {
  return integratorNames().name(kind);
}

const FieldTable<IntegratorSettings>& integratorTable() {
  using S = IntegratorSettings;
  static const FieldTable<S> table = [] {
    FieldTable<S> t("Integrator",
                    "The `integrator` block of a protocol (Simbody's integrators and the "
                    "project's Rosenbrock-W and Dormand-Prince methods).");
    t.choice("name", &S::kind, integratorNames(),
             "rk_merson: 4th order; rk3; rk_feldberg: 4(5); cpodes: BDF/Newton; "
             "semi_explicit_euler2; explicit_euler: fixed step, needs fixed_step_s; "
             "rosenbrock_w: 3rd order linearly implicit (ROS34PW2), for stiff muscles; "
             "dormand_prince: 5(4) explicit (DOPRI5), the arm's fastest: it evaluates "
             "the arm without realizing Simbody's stages")
        .number("accuracy", &S::accuracy, "-", Range::from(0, 1, false, true),
                "relative accuracy of the error control; 0: the default, 2e-06, or "
                "5e-07 where a controller feeds back through a neural delay (such a "
                "loop amplifies the local errors 15 to 50 times more)")
        .number("max_step_s", &S::max_step_s, "s", Range::nonNegative(),
                "largest step; 0: no limit (a delayed controller limits it to its delay)")
        .number("fixed_step_s", &S::fixed_step_s, "s", Range::nonNegative(),
                "> 0: fixed steps of this size; 0: error-controlled steps")
        .integer("max_steps", &S::max_steps, Range::from(1, 1e9),
                 "the run's bound on work: a run that needs more steps fails (exit 3)")
        .number("max_wall_s", &S::max_wall_s, "s", Range::nonNegative(),
                "> 0: a run that takes longer than this wall time fails (exit 3); 0: no "
                "budget");
    return t;
  }();
  return table;
}

void validate(const IntegratorSettings& s, const std::string& context) {
  integratorTable().validate(s, context);
  if (s.kind == IntegratorKind::kExplicitEuler && !(s.fixed_step_s > 0.0)) {
    throw InputError(context + ": integrator explicit_euler needs fixed_step_s > 0");
  }
}

std::unique_ptr<SimTK::Integrator> makeIntegrator(const SimTK::System& system,
                                                  const IntegratorSettings& settings) {
  std::unique_ptr<SimTK::Integrator> integ;
  switch (settings.kind) {
    case IntegratorKind::kRungeKuttaMerson:
      integ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
      break;
    case IntegratorKind::kRungeKutta3:
      integ = std::make_unique<SimTK::RungeKutta3Integrator>(system);
      break;
    case IntegratorKind::kRungeKuttaFeldberg:
      integ = std::make_unique<SimTK::RungeKuttaFeldbergIntegrator>(system);
      break;
    case IntegratorKind::kCPodes:
      integ = std::make_unique<SimTK::CPodesIntegrator>(system, SimTK::CPodes::BDF,
                                                        SimTK::CPodes::Newton);
      break;
    case IntegratorKind::kSemiExplicitEuler2:
      integ = std::make_unique<SimTK::SemiExplicitEuler2Integrator>(system);
      break;
    case IntegratorKind::kExplicitEuler:
      integ = std::make_unique<SimTK::ExplicitEulerIntegrator>(system);
      break;
    case IntegratorKind::kRosenbrockW:  // not one of Simbody's: the run loop's own
    case IntegratorKind::kDormandPrince:
      throw std::logic_error(std::string("makeIntegrator: ") +
                             integratorName(settings.kind) + " is run by runSimulation");
  }
  if (!(settings.accuracy > 0))
    throw std::logic_error("makeIntegrator: the accuracy is resolved by runSimulation");
  integ->setAccuracy(settings.accuracy);
  if (settings.max_step_s > 0.0) integ->setMaximumStepSize(settings.max_step_s);
  if (settings.fixed_step_s > 0.0) integ->setFixedStepSize(settings.fixed_step_s);
  return integ;
}

}  // namespace ehtm
