// Checkpoint and restore (issue 18, item 1): save_state() after N frames, M more frames; a fresh simulation built
// the same way restores the state and runs the same M frames: the two end bitwise equal, in the particles (state
// hash) and in every policy's state (the saved buffers are equal byte for byte). Bad data is refused with a clear
// error and leaves the simulation as it was.
#include <catch2/catch.hpp>

#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

#include <paintsph/paintsph.hpp>
#include "scenes/scenes.hpp"

#include "simulation_test_util.hpp"

namespace ps = paintsph;
using ps::real;
using ps::vec3;

namespace {
constexpr double frame = 1.0 / 60;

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
    check_round_trip(simulation_test::paint_on_paper<pol>, 6, 6);
  }
  SECTION("paint on paper: dfsph (warm starts by id), Fick, Lucas-Washburn") {
    using pol = ps::policies<ps::neighbor::uniform_grid, ps::pressure::dfsph, ps::viscosity::explicit_laplacian, ps::elasticity::von_mises,
                             ps::diffusion::fick, ps::absorption::lucas_washburn>;
    check_round_trip(simulation_test::paint_on_paper<pol>, 6, 6);
  }
  SECTION("Clavet ink with springs") { check_round_trip(simulation_test::ink, 10, 10); }
}

TEST_CASE(
    "checkpoint: a state from before the first frame restores into a stepped simulation, and a mid-run state "
    "into one that never stepped",
    "[simulation][checkpoint]") {
  // The paper map is built on the first sub-step: its geometry is part of the state (before, a start state
  // restored into a stepped simulation kept the stepped map's geometry, and a mid-run state restored into a fresh
  // simulation left lucas_washburn's per-cell scratch unsized).
  using pol = ps::policies<ps::neighbor::uniform_grid, ps::pressure::pcisph, ps::viscosity::explicit_laplacian, ps::elasticity::none,
                           ps::diffusion::fick, ps::absorption::lucas_washburn>;
  auto a = simulation_test::paint_on_paper<pol>();
  const auto start = a.save_state();
  const auto start_hash = ps::state_hash(a);
  for (int f = 0; f < 3; ++f) (void)a.advance(frame);
  a.restore_state(start);
  CHECK(ps::state_hash(a) == start_hash);
  CHECK(a.save_state() == start);
  auto fresh = simulation_test::paint_on_paper<pol>();
  for (int f = 0; f < 3; ++f) {
    (void)a.advance(frame);
    (void)fresh.advance(frame);
  }
  CHECK(ps::state_hash(a) == ps::state_hash(fresh));
  CHECK(a.save_state() == fresh.save_state());
  const auto mid = a.save_state();
  for (int f = 0; f < 2; ++f) (void)a.advance(frame);
  auto never_stepped = simulation_test::paint_on_paper<pol>();
  never_stepped.restore_state(mid);
  for (int f = 0; f < 2; ++f) (void)never_stepped.advance(frame);
  CHECK(ps::state_hash(never_stepped) == ps::state_hash(a));
  CHECK(never_stepped.save_state() == a.save_state());
}

TEST_CASE("checkpoint: the saved state holds what the simulation carries", "[simulation][checkpoint]") {
  auto sim = simulation_test::ink();
  for (int f = 0; f < 10; ++f) (void)sim.advance(frame);
  REQUIRE(sim.elasticity_policy().spring_count() > 0);
  const auto saved = sim.save_state();
  const std::size_t springs = sim.elasticity_policy().spring_count();
  sim.elasticity_policy().clear();
  sim.restore_state(saved);
  CHECK(sim.elasticity_policy().spring_count() == springs);
}

TEST_CASE("checkpoint: bad data is refused and the simulation is left as it was", "[simulation][checkpoint]") {
  auto sim = simulation_test::ink();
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

TEST_CASE("checkpoint: streams hold checkpoints among other data, and a cut stream is refused", "[simulation][checkpoint]") {
  auto a = simulation_test::ink();
  for (int f = 0; f < 3; ++f) (void)a.advance(frame);
  const auto first = a.save_state();
  std::stringstream file(std::ios::in | std::ios::out | std::ios::binary);
  file << "header";
  a.save_state(file);
  for (int f = 0; f < 3; ++f) (void)a.advance(frame);
  const auto second = a.save_state();
  a.save_state(file);
  file << "trailer";

  auto b = simulation_test::ink();
  std::string word(6, ' ');
  file.read(word.data(), 6);
  REQUIRE(word == "header");
  b.restore_state(file);
  CHECK(b.save_state() == first);
  b.restore_state(file);
  CHECK(b.save_state() == second);
  word.assign(7, ' ');
  file.read(word.data(), 7);
  CHECK(word == "trailer");

  // The same bytes cut short: refused, and b keeps the second state.
  const std::string whole = file.str();
  std::stringstream cut_second(whole.substr(6 + 8 + first.size(), 8 + second.size() / 2), std::ios::in | std::ios::binary);
  CHECK_THROWS_WITH(b.restore_state(cut_second), Catch::Contains("checkpoint.stream") && Catch::Contains("ended after"));
  CHECK(b.save_state() == second);
  std::stringstream empty(std::ios::in | std::ios::binary);
  CHECK_THROWS_WITH(b.restore_state(empty), Catch::Contains("checkpoint.stream"));
  CHECK(b.save_state() == second);
}
