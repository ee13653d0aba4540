#include "sim/integrator_settings.h"

#include <cmath>

#include "common/input_error.h"

namespace ehtm {

namespace {
constexpr IntegratorKind kAllKinds[] = {
    IntegratorKind::kRungeKuttaMerson,   IntegratorKind::kRungeKutta3,
    IntegratorKind::kRungeKuttaFeldberg, IntegratorKind::kCPodes,
    IntegratorKind::kSemiExplicitEuler2, IntegratorKind::kExplicitEuler};
}

const char* integratorName(IntegratorKind kind) {
  switch (kind) {
    case IntegratorKind::kRungeKuttaMerson:
      return "rk_merson";
    case IntegratorKind::kRungeKutta3:
      return "rk3";
    case IntegratorKind::kRungeKuttaFeldberg:
      return "rk_feldberg";
    case IntegratorKind::kCPodes:
      return "cpodes";
    case IntegratorKind::kSemiExplicitEuler2:
      return "semi_explicit_euler2";
    case IntegratorKind::kExplicitEuler:
      return "explicit_euler";
  }
  return "unknown";
}

IntegratorKind integratorFromName(const std::string& name, const std::string& context) {
  std::string all;
  for (IntegratorKind k : kAllKinds) {
    if (name == integratorName(k)) return k;
    all += std::string(all.empty() ? "" : ", ") + integratorName(k);
  }
  throw InputError(context + ": integrator \"" + name + "\" is not one of " + all);
}

void validate(const IntegratorSettings& s, const std::string& context) {
  if (!(s.accuracy > 0.0 && s.accuracy < 1.0)) {
    throw outOfRange(context, "accuracy", s.accuracy, "(0, 1)");
  }
  if (!(s.max_step_s >= 0.0 && std::isfinite(s.max_step_s))) {
    throw outOfRange(context, "max_step_s", s.max_step_s, "[0, inf) (0: no limit)");
  }
  if (!(s.fixed_step_s >= 0.0 && std::isfinite(s.fixed_step_s))) {
    throw outOfRange(context, "fixed_step_s", s.fixed_step_s,
                     "[0, inf) (0: variable step)");
  }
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
  }
  integ->setAccuracy(settings.accuracy);
  if (settings.max_step_s > 0.0) integ->setMaximumStepSize(settings.max_step_s);
  if (settings.fixed_step_s > 0.0) integ->setFixedStepSize(settings.fixed_step_s);
  return integ;
}

}  // namespace ehtm
