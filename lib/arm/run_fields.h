#pragma once
// The fields every run protocol shares, declared once for the elbow's
// protocol (arm_protocol.cpp) and a read model's (multibody/model_protocol.cpp):
// how long and how often (duration_s, dt_out_s, the integrator block), and
// how the run starts (gravity, initial_activation). Each takes accessors to
// the protocol's own members.

#include "arm/arm_protocol.h"
#include "common/field_table.h"
#include "sim/integrator_settings.h"

namespace ehtm {

template <class T, class Duration, class DtOut, class Integrator>
void addRunTimeFields(FieldTable<T>& t, Duration duration, DtOut dt_out,
                      Integrator integrator) {
  t.number("duration_s", duration, "s", Range::positive(), "simulated time").required();
  t.number("dt_out_s", dt_out, "s", Range::positive(), "output interval, at most duration_s");
  t.object("integrator", integrator, integratorTable(), "the integrator");
}

template <class T, class Gravity, class Initial>
void addRunStartFields(FieldTable<T>& t, Gravity gravity, Initial initial_activation) {
  t.boolean("gravity", gravity, "gravity on");
  t.choice("initial_activation", initial_activation, initialActivationNames(),
           "rest: q0 / gamma = 0; steady: what each muscle's STIM(0) settles to");
}

}  // namespace ehtm
