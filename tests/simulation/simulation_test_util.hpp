#pragma once
// Shared by the simulation tests: a vec3 from double literals, so scene coordinates need no real(...) casts, and
// the validated resting column, a drop of paint on paper and Clavet ink on a plate (built by several tests).

#include "paintsph/paintsph.hpp"
#include "scenes/scenes.hpp"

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

// A drop of elastic paint with two pigments falling on absorbing paper at 1 mm spacing: springs of state in the
// absorption (fronts, deposits), the diffusion, the viscosity's warm start and the pressure's.
template <class P>
inline typename paintsph::simulation_builder<P>::simulation_type paint_on_paper() {
  const paintsph::real dx = paintsph::real(1e-3);
  paintsph::simulation_settings s;
  s.spacing = dx;
  s.max_dt = paintsph::real(1e-3);
  s.reorder_interval = 3;
  paintsph::fluid_material m;
  m.kinematic_viscosity = paintsph::real(1e-4);
  m.elasticity = paintsph::real(0.5);
  m.diffusivity = paintsph::real(1e-7);
  m.diffusivity_weight = paintsph::real(1e-9);
  m.concentrations = {paintsph::real(0.1), paintsph::real(0.05)};
  paintsph::paper_material p;
  p.capillary_radius = paintsph::real(1e-6);
  p.porosity = paintsph::real(0.5);
  p.thickness = paintsph::real(0.02);
  return paintsph::simulation_builder<P>{}
      .settings(s)
      .add_paper(p, paintsph::shapes::box(v(-7e-3, -3e-3, -7e-3), v(7e-3, 0, 7e-3)))
      .add_fluid(m, paintsph::shapes::sphere(v(0, 4e-3, 0), 3 * dx), v(0, -0.3, 0))
      .build();
}

// Clavet ink on a plate: the springs are the state.
using clavet = paintsph::policies<paintsph::neighbor::uniform_grid, paintsph::pressure::clavet_relaxation,
                                  paintsph::viscosity::clavet_impulses, paintsph::elasticity::clavet_springs>;
inline paintsph::simulation_builder<clavet>::simulation_type ink() {
  paintsph::simulation_settings s;
  s.spacing = paintsph::real(0.01);
  s.domain = paintsph::aabb{v(-0.2, -0.05, -0.2), v(0.2, 0.2, 0.2)};
  return paintsph::simulation_builder<clavet>{}
      .settings(s)
      .add_wall(paintsph::shapes::box(v(-0.12, -0.03, -0.12), v(0.12, 0, 0.12)))
      .add_fluid(paintsph::fluid_material{}, paintsph::shapes::box(v(-0.04, 0.02, -0.04), v(0.04, 0.08, 0.04)))
      .build();
}

}  // namespace simulation_test
