// Moving boundaries (issue 16, item 5): with settings.move_boundaries a plate given a velocity moves every
// sub-step and pushes the fluid; the boundary neighbour grid follows it (and follows positions a user edits),
// so no fluid particle passes through the plate.
#include <catch2/catch.hpp>

#include <algorithm>

#include <fmt/format.h>

#include "paintsph/builder.hpp"
#include "simulation_test_util.hpp"

namespace ps = paintsph;
using ps::real;
using ps::vec3;

using simulation_test::v;

namespace {

// A tank 0.3 m long, water 6 cm deep at x in [0.06, 0.16], and left of it a 3-layer vertical plate (a wall box at
// x in [0.02, 0.05]) standing on the tank floor. The plate's particles are the boundary particles inside that box.
struct plate_scene {
  ps::basic_simulation<> sim;
  std::vector<std::size_t> plate;  // indices of the plate's boundary particles
};

plate_scene make(bool move) {
  const real s = real(0.01);
  ps::simulation_settings st;
  st.spacing = s;
  st.move_boundaries = move;
  ps::fluid_material water;
  water.kinematic_viscosity = real(1e-4);
  ps::simulation_builder<> b;
  b.settings(st)
      .add_wall(ps::shapes::container(v(0, 0, 0), v(0.3, 0.15, 0.06), 3 * s))
      .add_wall(ps::shapes::box(v(0.02, 0, 0), v(0.05, 0.12, 0.06)))
      .add_fluid(water, ps::shapes::box(v(0.06, 0, 0), v(0.16, 0.06, 0.06)));
  plate_scene p{b.build(), {}};
  const ps::aabb box{v(0.015, 0, 0), v(0.055, 0.125, 0.06)};
  for (std::size_t k = 0; k < p.sim.boundary().size(); ++k)
    if (box.contains(p.sim.boundary().positions[k])) p.plate.push_back(k);
  return p;
}

// A fluid particle behind the plate's face at a height the plate covers (it is 12 cm tall) passed through it;
// one higher up went over it.
bool through(const vec3& x, real face) { return x.x() < face && x.y() < real(0.12); }

real plate_face(const plate_scene& p) {
  real face = -1;  // the plate's leading face: its right-most particle centre, m
  for (const std::size_t k : p.plate) face = std::max(face, p.sim.boundary().positions[k].x());
  return face;
}
}  // namespace

TEST_CASE("a moving plate pushes the fluid and no particle passes through it", "[simulation][boundary]") {
  auto p = make(true);
  auto& sim = p.sim;
  REQUIRE(p.plate.size() == 3 * 12 * 6);
  const real speed = real(0.2);  // m/s along +x
  for (const std::size_t k : p.plate) sim.boundary().velocities[k] = vec3(speed, 0, 0);
  real min_x0 = 1;
  for (const auto& x : sim.particles().positions()) min_x0 = std::min(min_x0, x.x());
  std::size_t crossed = 0;
  for (int f = 0; f < 40; ++f) {  // 0.4 s: the plate moves 8 cm, from x = 0.05 to 0.13
    const auto r = sim.advance(0.01);
    REQUIRE_FALSE(r.non_finite_state);
    const real face = plate_face(p);
    for (const auto& x : sim.particles().positions())
      if (through(x, face)) ++crossed;
  }
  const real face = plate_face(p);
  real min_x = 1;
  for (const auto& x : sim.particles().positions())
    if (x.y() < real(0.12)) min_x = std::min(min_x, x.x());
  fmt::print(
      "moving plate: face at x = {:.3f} m after 0.4 s (started at 0.045), rearmost water particle {:.3f} m (was {:.3f}); "
      "particle-frames behind the face: {}\n",
      static_cast<double>(face), static_cast<double>(min_x), static_cast<double>(min_x0), crossed);
  CHECK(face == Approx(0.045 + 0.2 * 0.4).margin(1e-4));
  CHECK(crossed == 0);
  CHECK(min_x > face);
  CHECK(min_x > min_x0 + real(0.03));  // the water was pushed
}

TEST_CASE("boundary particles a user moves between frames are searched where they are", "[simulation][boundary]") {
  auto p = make(false);
  auto& sim = p.sim;
  // The water's left face (x = 0.065) is 2 spacings from the plate's face (x = 0.045): out of the plate's reach.
  auto face_density = [&] {
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < sim.particles().size(); ++i)
      if (sim.particles().positions()[i].x() < real(0.07)) {
        sum += static_cast<double>(sim.particles().densities()[i]);
        ++n;
      }
    return sum / static_cast<double>(n);
  };
  sim.refresh();
  const double before = face_density();
  // Moved by hand one spacing toward the water, the plate is within the support of the water's left face: its
  // particles must add to those densities (with the grid built once they were searched at the old place).
  for (const std::size_t k : p.plate) sim.boundary().positions[k].x() += real(0.01);
  sim.refresh();
  const double after = face_density();
  fmt::print("plate moved by hand: mean density of the water's left face {:.1f} -> {:.1f} kg/m^3\n", before, after);
  CHECK(after > before + 100);
}
