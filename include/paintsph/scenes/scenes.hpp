#pragma once
/// @file
/// The shared scenes: the same builders feed the validation tests, the examples and the benchmarks, so
/// the scene that is validated is the scene that is benchmarked and shown.

#include "paintsph/builder.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace scenes {

/// Water at rest in a closed-bottom, open-top tank (validation: hydrostatic pressure).
struct hydrostatic_column {
  real spacing = real(0.01);  ///< m
  real width = real(0.1);     ///< tank inner width along x and z, m
  real height = real(0.2);    ///< fill height H, m
  real wall_layers = 3;       ///< wall thickness in spacings
  /// Kinematic viscosity, m^2/s. Water's 1e-6 is far below what a 1 cm particle resolves; a numerical
  /// viscosity of this size damps the lattice's settling so the column comes to rest within seconds.
  real viscosity = real(2e-3);

  /// Inner tank box, m.
  [[nodiscard]] aabb tank() const { return {vec3::Zero(), vec3(width, real(1.5) * height, width)}; }

  /// Configures a builder with the tank and the water column.
  template <class P>
  simulation_builder<P>& configure(simulation_builder<P>& b) const {
    const aabb t = tank();
    fluid_material water;
    water.kinematic_viscosity = viscosity;
    b.spacing(spacing)
        .add_wall(shapes::container(t.lo, t.hi, wall_layers * spacing))
        .add_fluid(water, shapes::box(t.lo, vec3(width, height, width)));
    return b;
  }
};

/// Martin & Moyce dam break: a water column a wide and 2a high (n^2 = 2) released at one end of a tank.
struct dam_break {
  real spacing = real(0.01);     ///< m
  real a = real(0.1);            ///< column width, m (the column is 2a high)
  real tank_length = real(0.9);  ///< m, along x (9 a: the reference data reach z = 8 a)
  real depth = real(0.1);        ///< tank extent along z, m
  real wall_layers = 3;          ///< wall thickness in spacings
  real viscosity = real(1e-4);   ///< kinematic viscosity, m^2/s (numerical damping at this resolution)

  /// Inner tank box, m.
  [[nodiscard]] aabb tank() const { return {vec3::Zero(), vec3(tank_length, real(2.5) * a, depth)}; }

  /// Configures a builder with the tank and the water column.
  template <class P>
  simulation_builder<P>& configure(simulation_builder<P>& b) const {
    const aabb t = tank();
    fluid_material water;
    water.kinematic_viscosity = viscosity;
    b.spacing(spacing)
        .add_wall(shapes::container(t.lo, t.hi, wall_layers * spacing))
        .add_fluid(water, shapes::box(t.lo, vec3(a, 2 * a, depth)));
    return b;
  }

  /// Front position: the largest x of any fluid particle, plus half a spacing (the particle's extent), m.
  [[nodiscard]] real front(const particle_set& p) const {
    real xmax = 0;
    for (const auto& x : p.positions()) xmax = std::max(xmax, x.x());
    return xmax + spacing / 2;
  }
};

}  // namespace scenes

PAINTSPH_NAMESPACE_END
