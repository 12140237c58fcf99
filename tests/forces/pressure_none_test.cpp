// pressure::none (pressure/none.hpp): a scene without pressure builds, steps, and costs no pressure iterations.
#include <catch2/catch.hpp>

#include <paintsph/paintsph.hpp>

namespace ps = paintsph;
using ps::real;
using ps::vec3;

TEST_CASE("pressure::none builds and steps a falling block", "[pressure]") {
  static_assert(ps::pressure_policy<ps::pressure::none>);
  static_assert(!ps::pressure::none::enabled);
  using pol = ps::policies<ps::neighbor::uniform_grid, ps::pressure::none, ps::viscosity::explicit_laplacian>;
  ps::simulation_settings st;
  st.spacing = real(0.01);
  st.domain = {vec3(-1, -1, -1), vec3(1, 1, 1)};
  auto sim = ps::simulation_builder<pol>{}
                 .settings(st)
                 .pressure({})
                 .add_fluid(ps::fluid_material{}, ps::shapes::box(vec3::Zero(), vec3(real(0.05), real(0.05), real(0.05))))
                 .build();
  const std::size_t n = sim.particles().size();
  REQUIRE(n == 125);
  const auto r = sim.advance(real(0.05));
  CHECK_FALSE(r.non_finite_state);
  CHECK(r.substeps > 0);
  CHECK(r.pressure_iterations == 0);
  CHECK(r.max_density_error == 0);
  // Nothing but gravity acts on a block moving as one body: every particle fell (1/2) g t^2 (semi-implicit Euler
  // over the sub-steps gives slightly more).
  const real drop = real(0.5) * real(9.81) * real(0.05) * real(0.05);
  for (std::size_t i = 0; i < n; ++i) CHECK(sim.particles().velocities()[i].y() == Approx(-9.81 * 0.05).epsilon(1e-4));
  real y_min = 1;
  for (const auto& p : sim.particles().positions()) y_min = std::min(y_min, p.y());
  CHECK(y_min < real(0.005) - drop * real(0.99));
}
