// The adaptive time step on the paper's Jackson Pollock binder (mu_v = 80, mu_e = 1000; elasticity.hpp,
// pollock_binder()): a viscoelastic blob falls onto a plate and must stay stable with explicit and with
// implicit viscosity, the step limited by CFL, force, viscous (explicit only) and elastic limits.
//
// Size: spacing 5 mm (h = 1 cm, near the paper's 1.13 cm), a blob of radius 1.5 cm (136 particles) dropped from 1 cm
// above an 8 x 8 cm plate, 4 frames of 20 ms. The limits that set the step are local (0.015 h^2 / nu, 0.25 h /
// sqrt(mu_e / rho0), the gravity and CFL limits), so a larger blob gives the same step at more cost per step; the explicit
// run takes its 4,268 sub-steps at the viscous limit (1.9e-5 s). The blob lands at about 45 ms (0.44 m/s) and its
// kinetic energy (sampled per frame) is below 1% of its peak by 60 ms (the viscous time r^2 / nu is 3 ms, the elastic
// period r / sqrt(mu_e / rho0) about 15 ms), so the run covers the fall, the impact and the damped rebound; the blob
// stays within 1.3 cm of the axis, well inside the plate.
#include <fmt/format.h>
#include <catch2/catch.hpp>

#include <type_traits>

#include <paintsph/paintsph.hpp>

#include "scenes/scenes.hpp"

namespace ps = paintsph;
using ps::real;
using ps::vec3;

namespace {

template <class Viscosity>
void run_pollock(const char* name) {
  using pol = ps::policies<ps::neighbor::uniform_grid, ps::pressure::pcisph, Viscosity, ps::elasticity::von_mises>;
  const real s = real(0.005), r = real(0.015), drop = real(0.01), half = real(0.04);
  ps::simulation_settings st;
  st.spacing = s;
  st.max_dt = real(0.004);
  const ps::fluid_material paint = ps::scenes::pollock_binder();
  auto sim = ps::simulation_builder<pol>{}
                 .settings(st)
                 .add_fluid(paint, ps::shapes::sphere(vec3(0, r + drop, 0), r))
                 .add_wall(ps::shapes::box(vec3(-half, -3 * s, -half), vec3(half, 0, half)))
                 .build();
  const auto ctx_limit = [&] {
    const real h = sim.kernel().support();
    return std::pair{ps::viscosity::explicit_laplacian{}.settings.dt_factor * h * h / paint.kinematic_viscosity,
                     sim.elasticity_policy().settings.dt_factor * h / std::sqrt(paint.elasticity)};
  }();
  const auto [viscous_limit, elastic_limit] = ctx_limit;
  real max_ke = 0, ke = 0, max_rho_err = 0, dt_min = 1, dt_max = 0, min_y = 1;
  std::size_t steps = 0, viscosity_iterations = 0;
  const int frames = 4;
  for (int frame = 0; frame < frames; ++frame) {
    const auto rep = sim.advance(real(0.02));
    REQUIRE_FALSE(rep.non_finite_state);
    REQUIRE_FALSE(rep.dt_at_minimum);
    REQUIRE_FALSE(rep.frame_incomplete);
    CHECK_FALSE(rep.particles_left_domain);
    steps += rep.substeps;
    viscosity_iterations += rep.viscosity_iterations;
    dt_min = std::min(dt_min, rep.dt_min);
    dt_max = std::max(dt_max, rep.dt_max);
    max_rho_err = std::max(max_rho_err, rep.max_density_error);
    ke = 0;
    const auto v = sim.particles().velocities();
    for (std::size_t i = 0; i < v.size(); ++i) ke += real(0.5) * sim.particles().masses()[i] * v[i].squaredNorm();
    max_ke = std::max(max_ke, ke);
    for (const auto& p : sim.particles().positions()) min_y = std::min(min_y, p.y());
  }
  fmt::print(
      "Pollock blob ({} particles), {} viscosity: {} sub-steps over {} s, dt {:.2e} .. {:.2e} s (viscous limit {:.2e}, elastic {:.2e}), "
      "max density error {:.3f}, KE end/max {:.3f}, lowest particle y {:.4f} m, CG iterations {}\n",
      sim.particles().size(), name, steps, frames * 0.02, static_cast<double>(dt_min), static_cast<double>(dt_max),
      static_cast<double>(viscous_limit), static_cast<double>(elastic_limit), static_cast<double>(max_rho_err),
      static_cast<double>(ke / max_ke), static_cast<double>(min_y), viscosity_iterations);
  CHECK(dt_max <= elastic_limit * real(1.0001));
  if constexpr (std::is_same_v<Viscosity, ps::viscosity::explicit_laplacian>) CHECK(dt_max <= viscous_limit * real(1.0001));
  CHECK(ke < real(0.5) * max_ke);  // the impact is absorbed, not amplified
  CHECK(min_y > -real(0.5) * s);   // nobody crosses the plate
  CHECK(max_rho_err < real(0.2));
}

}  // namespace

TEST_CASE("Pollock parameters stay stable under the adaptive step with explicit viscosity", "[elasticity][stability]") {
  run_pollock<ps::viscosity::explicit_laplacian>("explicit");
}

TEST_CASE("Pollock parameters stay stable under the adaptive step with implicit viscosity", "[elasticity][stability]") {
  run_pollock<ps::viscosity::implicit>("implicit");
}
