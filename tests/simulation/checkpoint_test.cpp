// Checkpoint and restore (issue 18, item 1): save_state() after N frames, M more frames; a fresh simulation built
// the same way restores the state and runs the same M frames: the two end bitwise equal, in the particles (state
// hash) and in every policy's state (the saved buffers are equal byte for byte). Bad data is refused with a clear
// error and leaves the simulation as it was.
#include <catch2/catch.hpp>

#include <cstddef>
#include <vector>

#include <paintsph/paintsph.hpp>
#include <paintsph/scenes/scenes.hpp>

#include "simulation_test_util.hpp"

namespace ps = paintsph;
using ps::real;
using ps::vec3;

namespace {
constexpr double frame = 1.0 / 60;

// A drop of elastic paint with two pigments falling on absorbing paper at 1 mm spacing: springs of state in the
// absorption (fronts, deposits), the diffusion, the viscosity's warm start and the pressure's.
template <class P>
typename ps::simulation_builder<P>::simulation_type paint_on_paper() {
  const real dx = real(1e-3);
  ps::simulation_settings s;
  s.spacing = dx;
  s.max_dt = real(1e-3);
  s.reorder_interval = 3;
  ps::fluid_material m;
  m.kinematic_viscosity = real(1e-4);
  m.elasticity = real(0.5);
  m.diffusivity = real(1e-7);
  m.diffusivity_weight = real(1e-9);
  m.concentrations = {real(0.1), real(0.05)};
  ps::paper_material p;
  p.capillary_radius = real(1e-6);
  p.porosity = real(0.5);
  p.thickness = real(0.02);
  return ps::simulation_builder<P>{}
      .settings(s)
      .add_paper(p, ps::shapes::box(simulation_test::v(-7e-3, -3e-3, -7e-3), simulation_test::v(7e-3, 0, 7e-3)))
      .add_fluid(m, ps::shapes::sphere(simulation_test::v(0, 4e-3, 0), 3 * dx), simulation_test::v(0, -0.3, 0))
      .build();
}

// Clavet ink on a plate: the springs are the state.
using clavet = ps::policies<ps::neighbor::uniform_grid, ps::pressure::clavet_relaxation, ps::viscosity::clavet_impulses,
                            ps::elasticity::clavet_springs>;
ps::simulation_builder<clavet>::simulation_type ink() {
  ps::simulation_settings s;
  s.spacing = real(0.01);
  s.domain = ps::aabb{simulation_test::v(-0.2, -0.05, -0.2), simulation_test::v(0.2, 0.2, 0.2)};
  return ps::simulation_builder<clavet>{}
      .settings(s)
      .add_wall(ps::shapes::box(simulation_test::v(-0.12, -0.03, -0.12), simulation_test::v(0.12, 0, 0.12)))
      .add_fluid(ps::fluid_material{}, ps::shapes::box(simulation_test::v(-0.04, 0.02, -0.04), simulation_test::v(0.04, 0.08, 0.04)))
      .build();
}

// N frames, save, M frames on the original; a fresh simulation restores and runs M frames: both must match.
template <class Make>
void check_round_trip(Make make, int n, int m) {
  auto a = make();
  for (int f = 0; f < n; ++f) (void)a.advance(frame);
  const std::vector<std::byte> saved = a.save_state();
  for (int f = 0; f < m; ++f) (void)a.advance(frame);
  auto b = make();
  (void)b.advance(frame);  // a different state to overwrite
  b.restore_state(saved);
  CHECK(b.time() == Approx(static_cast<double>(n) * frame).epsilon(1e-12));
  CHECK(b.save_state() == saved);
  for (int f = 0; f < m; ++f) (void)b.advance(frame);
  CHECK(ps::state_hash(b) == ps::state_hash(a));
  CHECK(b.save_state() == a.save_state());
  CHECK(b.time() == a.time());
  CHECK(b.particles().size() == a.particles().size());
}
}  // namespace

TEST_CASE("checkpoint: a restored simulation continues bitwise as the saved one did", "[simulation][checkpoint]") {
  SECTION("default bundle, a resting column (pcisph warm pressures in the particles)") {
    check_round_trip(simulation_test::hydrostatic_column, 3, 3);
  }
  SECTION("paint on paper: pcisph, implicit viscosity, von Mises, curvature Fick, Lucas-Washburn, Akinci") {
    using pol =
        ps::policies<ps::neighbor::uniform_grid, ps::pressure::pcisph, ps::viscosity::implicit, ps::elasticity::von_mises,
                     ps::diffusion::curvature_fick, ps::absorption::lucas_washburn, ps::kernels::cubic_spline, ps::surface_tension::akinci>;
    check_round_trip(paint_on_paper<pol>, 6, 6);
  }
  SECTION("paint on paper: dfsph (warm starts by id), Fick, Lucas-Washburn") {
    using pol = ps::policies<ps::neighbor::uniform_grid, ps::pressure::dfsph, ps::viscosity::explicit_laplacian, ps::elasticity::von_mises,
                             ps::diffusion::fick, ps::absorption::lucas_washburn>;
    check_round_trip(paint_on_paper<pol>, 6, 6);
  }
  SECTION("Clavet ink with springs") { check_round_trip(ink, 10, 10); }
}

TEST_CASE("checkpoint: the saved state holds what the simulation carries", "[simulation][checkpoint]") {
  auto sim = ink();
  for (int f = 0; f < 10; ++f) (void)sim.advance(frame);
  REQUIRE(sim.elasticity_policy().spring_count() > 0);
  const auto saved = sim.save_state();
  const std::size_t springs = sim.elasticity_policy().spring_count();
  sim.elasticity_policy().clear();
  sim.restore_state(saved);
  CHECK(sim.elasticity_policy().spring_count() == springs);
}

TEST_CASE("checkpoint: bad data is refused and the simulation is left as it was", "[simulation][checkpoint]") {
  auto sim = ink();
  for (int f = 0; f < 3; ++f) (void)sim.advance(frame);
  const auto before = sim.save_state();
  const auto hash = ps::state_hash(sim);
  auto unchanged = [&] {
    CHECK(sim.save_state() == before);
    CHECK(ps::state_hash(sim) == hash);
  };
  SECTION("empty and truncated data") {
    CHECK_THROWS_WITH(sim.restore_state({}), Catch::Contains("checkpoint") && Catch::Contains("save_state"));
    unchanged();
    for (const std::size_t keep : {std::size_t{8}, std::size_t{40}, before.size() / 2, before.size() - 1}) {
      INFO("bytes kept " << keep);
      const std::vector<std::byte> cut(before.begin(), before.begin() + static_cast<std::ptrdiff_t>(keep));
      CHECK_THROWS_WITH(sim.restore_state(cut), Catch::Contains("checkpoint"));
      unchanged();
    }
  }
  SECTION("trailing bytes") {
    auto longer = before;
    longer.push_back(std::byte{0});
    CHECK_THROWS_WITH(sim.restore_state(longer), Catch::Contains("checkpoint") && Catch::Contains("1 bytes after the state"));
    unchanged();
  }
  SECTION("another format") {
    auto other = before;
    other[8] = std::byte{99};  // the format number follows the 8-byte magic
    CHECK_THROWS_WITH(sim.restore_state(other), Catch::Contains("checkpoint.format") && Catch::Contains("99"));
    unchanged();
  }
  SECTION("another policy bundle") {
    auto water = simulation_test::hydrostatic_column();
    CHECK_THROWS_WITH(sim.restore_state(water.save_state()), Catch::Contains("checkpoint.policies"));
    unchanged();
  }
  SECTION("a corrupted array count") {
    auto corrupt = before;
    // The first array after the header and the clock (time, carried time, two counters, the force limit) is the
    // fluid's id table; a huge count cannot fit in the data.
    const std::size_t at = 8 + 4 + 4 + 8 + 8 + 8 + 8 + 8 + 8 + 8 + sizeof(real) + 8 + 4;
    REQUIRE(at + 8 <= corrupt.size());
    for (std::size_t k = 0; k < 8; ++k) corrupt[at + k] = std::byte{0x7f};
    CHECK_THROWS_WITH(sim.restore_state(corrupt), Catch::Contains("checkpoint"));
    unchanged();
  }
}
