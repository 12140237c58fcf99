#pragma once
// Shared by the simulation tests: a vec3 from double literals, so scene coordinates need no real(...) casts.

#include "paintsph/core/vec.hpp"

namespace simulation_test {

inline paintsph::vec3 v(double x, double y, double z) {
  using paintsph::real;
  return paintsph::vec3(real(x), real(y), real(z));
}

}  // namespace simulation_test
