// grab / drag: the seed's click-and-drag.
#include <catch2/catch.hpp>

#include <fmt/format.h>

#include "paintsph/builder.hpp"
#include "paintsph/forces/clavet_viscosity.hpp"
#include "paintsph/interaction.hpp"
#include "paintsph/pressure/clavet_relaxation.hpp"

namespace ps = paintsph;
using ps::real;
using ps::vec3;

TEST_CASE("drag: moves only the particles it selected") {
  ps::particle_set p;
  for (int i = 0; i < 10; ++i) p.add(vec3(real(0.01) * static_cast<real>(i), 0, 0), 1, 0);
  ps::drag_handle h = ps::grab(p, vec3(0, 0, 0), real(0.025));  // particles 0, 1, 2
  REQUIRE(h.size() == 3);
  const vec3 target(0, real(0.1), 0);
  CHECK(ps::drag(p, h, target, real(10), real(1) / 60) == 3);
  const auto v = p.velocities();
  for (std::size_t i = 0; i < 10; ++i) {
    if (i < 3) {
      // toward target + offset, at rate 10 1/s: v = 10 * (0, 0.1, 0) for every grabbed particle.
      CHECK(v[i].x() == Approx(0).margin(1e-6));
      CHECK(v[i].y() == Approx(1.0));
    } else {
      CHECK(v[i] == vec3::Zero());
    }
  }
  // The handle follows its particles through a reorder.
  std::vector<std::uint32_t> order{9, 8, 7, 6, 5, 4, 3, 2, 1, 0};
  p.reorder(order);
  for (auto& q : p.velocities()) q = vec3::Zero();
  CHECK(ps::drag(p, h, target, real(1000), real(0.01)) == 3);  // rate capped at 1/dt = 100 1/s
  for (std::size_t i = 0; i < 10; ++i) {
    const bool grabbed = p.ids()[i] < 3;
    CHECK((p.velocities()[i] != vec3::Zero()) == grabbed);
    if (grabbed) CHECK(p.velocities()[i].y() == Approx(10.0));
  }
}

TEST_CASE("drag: in a simulation the grabbed group follows the target, the rest stays") {
  using pol = ps::policies<ps::neighbor::uniform_grid, ps::pressure::clavet_relaxation, ps::viscosity::clavet_impulses>;
  const real s = real(0.01);
  auto sim = ps::simulation_builder<pol>{}
                 .spacing(s)
                 .gravity(vec3::Zero())
                 .add_fluid(ps::fluid_material{}, ps::shapes::box(vec3::Zero(), vec3(4 * s, 4 * s, 4 * s)))
                 .add_fluid(ps::fluid_material{}, ps::shapes::box(vec3(20 * s, 0, 0), vec3(24 * s, 4 * s, 4 * s)))
                 .build();
  const vec3 grab_point(2 * s, 2 * s, 2 * s);
  ps::drag_handle h = ps::grab(sim.particles(), grab_point, 3 * s);
  REQUIRE(h.size() > 0);
  std::vector<vec3> start(sim.particles().size());
  for (std::size_t i = 0; i < start.size(); ++i) start[sim.particles().ids()[i]] = sim.particles().positions()[i];
  const real frame = real(1) / 60;
  vec3 target = grab_point;
  for (int f = 0; f < 30; ++f) {
    target += vec3(0, real(0.1) * frame, 0);  // 0.1 m/s upward
    ps::drag(sim.particles(), h, target, 20, frame);
    REQUIRE_FALSE(sim.advance(frame).non_finite_state);
  }
  // The far group only rearranges under its own cohesion (its centroid stays: internal forces keep
  // momentum); the grabbed particles travel with the target.
  vec3 other0 = vec3::Zero(), other1 = vec3::Zero(), grabbed0 = vec3::Zero(), grabbed1 = vec3::Zero();
  std::size_t n_other = 0, n_grabbed = 0;
  for (std::size_t i = 0; i < sim.particles().size(); ++i) {
    const ps::particle_id id = sim.particles().ids()[i];
    if (start[id].x() > 10 * s) {
      other0 += start[id];
      other1 += sim.particles().positions()[i];
      ++n_other;
    } else if (std::find(h.ids.begin(), h.ids.end(), id) != h.ids.end()) {
      grabbed0 += start[id];
      grabbed1 += sim.particles().positions()[i];
      ++n_grabbed;
    }
  }
  const real moved_other = (other1 - other0).norm() / static_cast<real>(n_other);
  const vec3 moved_grabbed = (grabbed1 - grabbed0) / static_cast<real>(n_grabbed);
  INFO(fmt::format("grabbed centroid moved ({:.4f}, {:.4f}, {:.4f}) m, the far group's centroid {:.6f} m", moved_grabbed.x(),
                   moved_grabbed.y(), moved_grabbed.z(), moved_other));
  CHECK(moved_grabbed.y() > real(0.03));
  CHECK(moved_other < real(1e-4));
}
