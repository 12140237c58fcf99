#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "paintsph/builder.hpp"
#include "paintsph/diffusion/fick.hpp"
#include "simulation_test_util.hpp"

namespace ps = paintsph;
using ps::real;
using ps::vec3;

using simulation_test::v;

namespace {

// A 5 x 5 x 5 block of water on a 2 cm plate that covers only the left half of it (x < 0.025 m). The right
// half falls past the plate's edge and, 3 cm below the plate, out of the domain.
ps::basic_simulation<> ledge(bool remove) {
  ps::simulation_settings st;
  st.spacing = real(0.01);
  st.remove_outside = remove;
  ps::simulation_builder<> b;
  b.settings(st)
      .domain(ps::aabb{v(-0.05, -0.05, -0.05), v(0.1, 0.1, 0.1)})
      .add_wall(ps::shapes::box(v(-0.02, -0.02, -0.02), v(0.025, 0, 0.07)))
      .add_fluid(ps::fluid_material{}, ps::shapes::box(vec3(0, 0, 0), v(0.05, 0.05, 0.05)));
  return b.build();
}
}  // namespace

TEST_CASE("particles that leave the domain are kept and flagged by default", "[simulation][domain]") {
  auto sim = ledge(false);
  const std::size_t n0 = sim.particles().size();
  bool flagged = false;
  std::size_t outside = 0;
  for (int f = 0; f < 20 && !flagged; ++f) {
    const auto r = sim.advance(real(0.01));
    flagged = r.particles_left_domain;
    outside = r.particles_outside;
    CHECK(r.removed_outside == 0);
  }
  CHECK(flagged);
  CHECK(outside > 0);
  CHECK(sim.particles().size() == n0);
}

TEST_CASE("remove_outside removes and counts the particles that leave the domain", "[simulation][domain]") {
  auto sim = ledge(true);
  const std::size_t n0 = sim.particles().size();
  std::size_t removed = 0;
  for (int f = 0; f < 20; ++f) {
    const auto r = sim.advance(real(0.01));
    removed += r.removed_outside;
    CHECK_FALSE(r.particles_left_domain);
    CHECK(r.particles_outside == 0);
  }
  // Every particle is accounted for: those still in the domain plus those removed.
  CHECK(removed > 0);
  CHECK(sim.particles().size() + removed == n0);
  for (const auto& x : sim.particles().positions()) CHECK(sim.settings().domain.contains(x));
}

namespace {
// The ledge with two colours side by side that mix by Fick diffusion while the right one falls off: what a
// removed particle carries changes during the frame it leaves in.
using mixing_policies = ps::policies<ps::neighbor::uniform_grid, ps::pressure::pcisph, ps::viscosity::explicit_laplacian,
                                     ps::elasticity::none, ps::diffusion::fick, ps::absorption::none>;
ps::basic_simulation<mixing_policies> mixing_ledge() {
  ps::simulation_settings st;
  st.spacing = real(0.01);
  st.remove_outside = true;
  ps::fluid_material blue;
  blue.diffusivity = real(1e-5);  // mixes across the seam within the run
  blue.concentrations = {real(0.3), real(0)};
  ps::fluid_material yellow = blue;
  yellow.rest_density = real(1200);
  yellow.concentrations = {real(0), real(0.2)};
  ps::simulation_builder<mixing_policies> b;
  b.settings(st)
      .domain(ps::aabb{v(-0.05, -0.05, -0.05), v(0.1, 0.1, 0.1)})
      .add_wall(ps::shapes::box(v(-0.02, -0.02, -0.02), v(0.025, 0, 0.07)))
      .add_fluid(blue, ps::shapes::box(vec3(0, 0, 0), v(0.025, 0.05, 0.05)))
      .add_fluid(yellow, ps::shapes::box(v(0.025, 0, 0), v(0.05, 0.05, 0.05)));
  return b.build();
}

struct contents {
  double mass = 0, volume = 0;
  std::vector<double> pigment;
};
template <class Sim>
contents fluid_contents(const Sim& sim) {
  contents c;
  const auto& f = sim.particles();
  c.pigment.assign(f.pigment_count(), 0.0);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double m = static_cast<double>(f.masses()[i]);
    c.mass += m;
    c.volume += m / static_cast<double>(sim.materials()[f.materials()[i]].rest_density);
    for (std::size_t q = 0; q < c.pigment.size(); ++q) c.pigment[q] += m * static_cast<double>(f.concentration(i)[q]);
  }
  return c;
}
}  // namespace

TEST_CASE("removed_outside() holds what the removed particles carried as they left: fluid + removed is conserved", "[simulation][domain]") {
  auto sim = mixing_ledge();
  const contents start = fluid_contents(sim);
  REQUIRE(start.pigment.size() == 2);
  CHECK(sim.removed_outside().particles == 0);
  std::size_t removed = 0;
  for (int f = 0; f < 20; ++f) removed += sim.advance(real(0.01)).removed_outside;
  REQUIRE(removed > 0);
  const ps::removed_contents& out = sim.removed_outside();
  CHECK(out.particles == removed);
  const contents now = fluid_contents(sim);
  // Removal moves each particle's contents, in double, from the fluid to the tally; Fick diffusion conserves
  // pigment to float rounding (carried remainders), so the sums agree to far below 1e-6.
  CHECK(std::abs(now.mass + out.mass - start.mass) <= 1e-9 * start.mass);
  CHECK(std::abs(now.volume + out.volume - start.volume) <= 1e-9 * start.volume);
  REQUIRE(out.pigment.size() == 2);
  for (std::size_t q = 0; q < 2; ++q) CHECK(std::abs(now.pigment[q] + out.pigment[q] - start.pigment[q]) <= 1e-6 * start.pigment[q]);
  // Both colours left: the blue that diffused into the falling yellow went with it.
  CHECK(out.pigment[0] > 0);
  CHECK(out.pigment[1] > 0);
}

TEST_CASE("removed_outside() is saved and restored with the state", "[simulation][domain][checkpoint]") {
  auto sim = mixing_ledge();
  for (int f = 0; f < 12; ++f) (void)sim.advance(real(0.01));
  const auto saved = sim.save_state();
  const ps::removed_contents at_save = sim.removed_outside();
  for (int f = 0; f < 8; ++f) (void)sim.advance(real(0.01));
  REQUIRE(sim.removed_outside().particles > at_save.particles);
  sim.restore_state(saved);
  CHECK(sim.removed_outside().particles == at_save.particles);
  CHECK(sim.removed_outside().mass == at_save.mass);
  CHECK(sim.removed_outside().pigment == at_save.pigment);
}
