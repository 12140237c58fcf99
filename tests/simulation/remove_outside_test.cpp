#include <catch2/catch.hpp>

#include "paintsph/builder.hpp"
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
