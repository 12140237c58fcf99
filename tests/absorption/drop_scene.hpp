#pragma once
// A small drop falling on a sheet of paper, shared by the absorption tests.
#include <cmath>
#include <vector>

#include <paintsph/paintsph.hpp>

namespace drop_scene {

namespace ps = paintsph;
using ps::real;
using ps::vec3;

using sim_type = ps::basic_simulation<ps::policies<ps::neighbor::uniform_grid, ps::pressure::pcisph, ps::viscosity::explicit_laplacian,
                                                   ps::elasticity::none, ps::diffusion::none, ps::absorption::lucas_washburn>>;

inline constexpr real spacing = real(1e-3);  // m

/// Water carrying two pigments. The flow viscosity nu is raised (1e-4 m^2/s by default) because these SPH
/// drops have no surface tension: at water's 1e-6 m^2/s a 0.3 m/s impact splashes the drop into a monolayer
/// that runs off the sheet. Absorption uses the dynamic viscosity, which stays water's 1e-3 Pa s.
inline ps::fluid_material watercolor(real nu = real(1e-4)) {
  ps::fluid_material w;
  w.name = "watercolor";
  w.rest_density = 1000;
  w.kinematic_viscosity = nu;
  w.surface_tension = real(0.0728);
  w.dynamic_viscosity = real(1e-3);
  w.absorbable_fraction = 1;
  w.concentrations = {real(0.1), real(0.05)};
  return w;
}

/// Paper that absorbs a 1 mm particle in about 10 ms (r_c = 1e-5 m, water: l^2/t = 3.6e-4 m^2/s). The sheet
/// is scaled thick (porosity 0.5, thickness 2 cm) so its pores can take the whole drop: a real 0.2 mm sheet
/// saturates under a drop this deep and leaves a puddle (which `saturation` models).
inline ps::paper_material absorbent_paper() {
  ps::paper_material p;
  p.name = "watercolor paper";
  p.capillary_radius = real(1e-5);
  p.porosity = real(0.5);
  p.thickness = real(0.02);
  return p;
}

/// The same sheet with a radius 1000x smaller (canvas: l^2/t 1000x lower).
inline ps::paper_material canvas() {
  ps::paper_material p = absorbent_paper();
  p.name = "canvas";
  p.capillary_radius = real(1e-8);
  return p;
}

/// Builds a drop of radius `radius` (m) at height `drop_height` above a sheet 2 `half_width` wide (m) and three
/// spacings thick, falling at 0.3 m/s, at particle spacing `dx` (m).
inline sim_type build(const ps::paper_material& paper, const ps::fluid_material& liquid, real radius = real(0.006),
                      real drop_height = real(0.009), ps::absorption::lucas_washburn::settings_type a = {}, real dx = spacing,
                      real half_width = real(0.02)) {
  ps::simulation_settings s;
  s.spacing = dx;
  s.max_dt = real(1e-3);
  return ps::simulation_builder<sim_type::policies_type>{}
      .settings(s)
      .add_paper(paper, ps::shapes::box(vec3(-half_width, -3 * dx, -half_width), vec3(half_width, real(0), half_width)))
      .add_fluid(liquid, ps::shapes::sphere(vec3(0, drop_height, 0), radius), vec3(0, real(-0.3), 0))
      .absorption(a)
      .build();
}

/// Pigment k carried by the fluid, kg.
inline double fluid_pigment(const sim_type& sim, std::size_t k) {
  const auto& f = sim.particles();
  double sum = 0;
  for (std::size_t i = 0; i < f.size(); ++i) sum += static_cast<double>(f.masses()[i]) * static_cast<double>(f.concentration(i)[k]);
  return sum;
}

/// Pigment k deposited on the paper particles, kg.
inline double boundary_pigment(const sim_type& sim, std::size_t k) {
  const auto& b = sim.boundary();
  double sum = 0;
  for (std::size_t i = 0; i < b.size(); ++i) sum += static_cast<double>(b.deposited[i * b.pigment_count + k]);
  return sum;
}

/// Liquid volume still in the fluid, m^3.
inline double fluid_volume(const sim_type& sim) {
  const auto& f = sim.particles();
  double sum = 0;
  for (std::size_t i = 0; i < f.size(); ++i)
    sum += static_cast<double>(f.masses()[i]) / static_cast<double>(sim.materials()[f.materials()[i]].rest_density);
  return sum;
}

/// Liquid volume held by the paper particles (boundary_set::wetness), m^3.
inline double boundary_wetness(const sim_type& sim) {
  double sum = 0;
  for (const real w : sim.boundary().wetness) sum += static_cast<double>(w);
  return sum;
}

/// What is left standing on the sheet, per map cell: binder residue height plus the volume-equivalent
/// height of the liquid still there (fluid particles within 2 cm of the surface), m.
inline std::vector<double> standing_height(const sim_type& sim) {
  const auto& map = sim.absorption_policy().map();
  std::vector<double> h(map.cell_count(), 0.0);
  for (std::size_t c = 0; c < h.size(); ++c) h[c] = static_cast<double>(map.residue()[c]);
  const auto& f = sim.particles();
  const double area = static_cast<double>(map.cell_area());
  for (std::size_t i = 0; i < f.size(); ++i) {
    const vec3 x = f.positions()[i];
    if (x.y() < map.spec().surface_y - real(0.005) || x.y() > map.spec().surface_y + real(0.02)) continue;
    const double v = static_cast<double>(f.masses()[i]) / static_cast<double>(sim.materials()[f.materials()[i]].rest_density);
    h[map.cell_of(x.x(), x.z())] += v / area;
  }
  return h;
}

/// Total pigment k (on the map plus in the standing liquid) per map cell, kg/m^2.
inline std::vector<double> pigment_layer(const sim_type& sim, std::size_t k) {
  const auto& map = sim.absorption_policy().map();
  std::vector<double> a(map.cell_count(), 0.0);
  for (std::size_t c = 0; c < a.size(); ++c) a[c] = static_cast<double>(map.pigment()[c * map.pigment_count() + k]);
  const auto& f = sim.particles();
  const double area = static_cast<double>(map.cell_area());
  for (std::size_t i = 0; i < f.size(); ++i) {
    const vec3 x = f.positions()[i];
    if (x.y() < map.spec().surface_y - real(0.005) || x.y() > map.spec().surface_y + real(0.02)) continue;
    a[map.cell_of(x.x(), x.z())] += static_cast<double>(f.masses()[i]) * static_cast<double>(f.concentration(i)[k]) / area;
  }
  return a;
}

}  // namespace drop_scene
