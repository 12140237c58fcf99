#pragma once
// The validated 3D dam break (scenes::dam_break) at a chosen particle count, shared by bench/scenes/dam_break_bench.cpp
// (PCISPH against WCSPH and DFSPH) and bench/scenes/soak.cpp (the 1M-particle stress run).
#include <cmath>
#include <cstddef>

#include <paintsph/paintsph.hpp>
#include "scenes/scenes.hpp"

namespace paintsph_bench {

/// The dam break whose column (a = 0.1 m, 2a high, depth 0.1 m) holds about `particles` fluid particles: the
/// spacing s with a * 2a * depth / s^3 = particles.
inline paintsph::scenes::dam_break dam_break_of(std::size_t particles) {
  paintsph::scenes::dam_break scene;
  const double volume = static_cast<double>(scene.a * 2 * scene.a * scene.depth);
  scene.spacing = static_cast<paintsph::real>(std::cbrt(volume / static_cast<double>(particles)));
  return scene;
}

/// Builds dam_break_of(particles) with policies P, simulation settings `settings` (the scene sets the spacing) and
/// the pressure solver's settings `pressure`.
template <class P>
paintsph::basic_simulation<P> build_dam_break(std::size_t particles, const paintsph::simulation_settings& settings,
                                              const typename P::pressure_type::settings_type& pressure) {
  const paintsph::scenes::dam_break scene = dam_break_of(particles);
  paintsph::simulation_builder<P> b;
  b.settings(settings);
  scene.configure(b);
  b.pressure(pressure);
  return b.build();
}

}  // namespace paintsph_bench
