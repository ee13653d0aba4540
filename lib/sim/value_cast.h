#pragma once
// Typed access to state variables and cache entries that this project
// allocated itself, with a given type: a static_cast instead of the
// dynamic_cast of SimTK::Value<T>::downcast on the per-realization path
// (3 % of the instructions of the 3 s arm protocol in callgrind). Use only on
// indices allocated with `new SimTK::Value<T>`.

#include <Simbody.h>

namespace ehtm {

template <class T>
const T& valueOf(const SimTK::AbstractValue& v) {
  return static_cast<const SimTK::Value<T>&>(v).get();
}

template <class T>
T& updValueOf(SimTK::AbstractValue& v) {
  return static_cast<SimTK::Value<T>&>(v).upd();
}

}  // namespace ehtm
