#pragma once
// Shared by the simulation tests: a vec3 from double literals, so scene coordinates need no real(...) casts, and
// the validated resting column.

#include "paintsph/core/vec.hpp"
#include "paintsph/scenes/scenes.hpp"

namespace simulation_test {

inline paintsph::vec3 v(double x, double y, double z) {
  using paintsph::real;
  return paintsph::vec3(real(x), real(y), real(z));
}

/// The validated hydrostatic column (scenes::hydrostatic_column) under the default bundle, at t = 0.
inline paintsph::simulation hydrostatic_column() {
  paintsph::scenes::hydrostatic_column scene;
  paintsph::simulation_builder<> b;
  scene.configure(b);
  return b.build();
}

}  // namespace simulation_test
