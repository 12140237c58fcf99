// A cube of liquid becomes a sphere in zero gravity; a drop on a wall stays rounded under gravity; the none
// policy and gamma = 0 leave the old behaviour unchanged.
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>

#include "surface_tension/drop_fixture.hpp"

using namespace surface_tension_test;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TEST_CASE("surface tension: a cube of water in zero gravity becomes a sphere", "[surface_tension]") {
  const auto t0 = std::chrono::steady_clock::now();
  const real s = real(1e-3);
  const int edge = 12;  // particles per edge
  ps::simulation_settings st;
  st.spacing = s;
  st.gravity = vec3::Zero();
  const real half = real(edge) * s / 2;
  // 0.5 s; nu = 1e-4 m^2/s damps the cube's l = 4 corners in about R^2 / (27 nu) = 20 ms.
  auto sim = ps::simulation_builder<akinci_policies>{}
                 .settings(st)
                 .add_fluid(liquid(real(0.0728), real(1e-4)), ps::shapes::box(vec3::Constant(-half), vec3::Constant(half)))
                 .build();
  const shape_measure before = asphericity(sim.particles(), sim.fluid_neighbors());
  double worst_p = 0, p_scale = 0;
  real at_03 = 0;
  // The measure of one frame is noisy (the surface particles' jitter): frame to frame it ranged 2.3-5.3% over
  // 0.25-0.5 s. The settled shape is its mean over the last 0.1 s.
  double settled = 0;
  for (int f = 0; f < 50; ++f) {
    sim.advance(0.01);
    if (f == 29) at_03 = asphericity(sim.particles(), sim.fluid_neighbors()).asphericity;
    if (f >= 40) settled += static_cast<double>(asphericity(sim.particles(), sim.fluid_neighbors()).asphericity) / 10;
    const momentum p = linear_momentum(sim.particles());
    worst_p = std::max(worst_p, static_cast<double>(p.total.norm()));
    p_scale = std::max(p_scale, static_cast<double>(p.magnitude));
  }
  const shape_measure after = asphericity(sim.particles(), sim.fluid_neighbors());
  std::printf(
      "cube -> sphere (%zu particles): asphericity %.4f -> %.4f at 0.3 s -> %.4f at 0.5 s, mean %.4f over 0.4-0.5 s (raw spread of all "
      "surface particles %.3f -> "
      "%.3f, "
      "%zu surface particles), |P| %.3g of sum |m v| %.3g kg m/s, %.1f s\n",
      sim.particles().size(), static_cast<double>(before.asphericity), static_cast<double>(at_03), static_cast<double>(after.asphericity),
      settled, static_cast<double>(before.raw_spread), static_cast<double>(after.raw_spread), after.surface, worst_p, p_scale,
      seconds_since(t0));
  CHECK(before.asphericity > real(0.3));  // the measure sees the cube
  CHECK(settled < 0.05);
  CHECK(worst_p < 1e-5 * p_scale);
}

namespace {

struct sessile {
  real height = 0, foot = 0;  // m
};

// A drop of radius 6 spacings (spacing 0.4 mm: R = 2.4 mm, Bond number rho g R^2 / gamma = 0.78) released at rest
// half a spacing above a non-absorbing floor (a plate 16 mm wide), after 0.15 s. Height: top particle over the floor; footprint
// radius: farthest particle of the bottom layer from the drop's vertical axis (both plus half a spacing).
template <class P>
sessile rest_drop(real gamma, ps::basic_simulation<P>* out = nullptr) {
  const real s = real(4e-4), r = 6 * s;
  ps::simulation_settings st;
  st.spacing = s;
  auto sim = ps::simulation_builder<P>{}
                 .settings(st)
                 .add_wall(ps::shapes::box(vec3(-20 * s, -3 * s, -20 * s), vec3(20 * s, 0, 20 * s)))
                 .add_fluid(liquid(gamma, real(1e-5)), ps::shapes::sphere(vec3(0, r + s, 0), r))
                 .build();
  for (int f = 0; f < 15; ++f) sim.advance(0.01);
  const auto x = sim.particles().positions();
  const vec3 c = centre_of_mass(sim.particles());
  sessile d;
  for (const vec3& p : x) d.height = std::max(d.height, p.y() + s / 2);
  for (const vec3& p : x)
    if (p.y() >= 0 && p.y() < real(1.5) * s) d.foot = std::max(d.foot, std::hypot(p.x() - c.x(), p.z() - c.z()) + s / 2);
  if (out) *out = std::move(sim);
  return d;
}

}  // namespace

TEST_CASE("surface tension: a drop on a wall stays rounded under gravity, without it the drop slumps", "[surface_tension]") {
  const auto t0 = std::chrono::steady_clock::now();
  const sessile with = rest_drop<akinci_policies>(real(0.0728));
  const sessile without = rest_drop<ps::policies<>>(real(0.0728));
  std::printf(
      "drop on a wall, R = 2.4 mm: with surface tension height %.2f mm, footprint radius %.2f mm (ratio %.2f); "
      "without: %.2f mm, %.2f mm (ratio %.2f); %.1f s\n",
      static_cast<double>(with.height * 1e3), static_cast<double>(with.foot * 1e3), static_cast<double>(with.height / with.foot),
      static_cast<double>(without.height * 1e3), static_cast<double>(without.foot * 1e3),
      static_cast<double>(without.height / without.foot), seconds_since(t0));
  CHECK(with.height / with.foot > real(0.8));
  CHECK(with.height / with.foot > 3 * (without.height / without.foot));
}

TEST_CASE("surface tension: akinci with gamma = 0 reproduces surface_tension::none bitwise", "[surface_tension]") {
  const real s = real(1e-3);
  const auto build = [&]<class P>(P) {
    return ps::simulation_builder<P>{}
        .spacing(s)
        .add_wall(ps::shapes::container(vec3(0, 0, 0), vec3(0.012f, 0.012f, 0.012f), 3 * s))
        .add_fluid(liquid(0, real(1e-6)), ps::shapes::box(vec3(0, 0, 0), vec3(0.006f, 0.008f, 0.012f)))
        .build();
  };
  auto a = build(akinci_policies{});
  auto b = build(ps::policies<>{});
  for (int f = 0; f < 5; ++f) {
    a.advance(0.01);
    b.advance(0.01);
  }
  REQUIRE(a.particles().size() == b.particles().size());
  bool same = true;
  for (std::size_t i = 0; i < a.particles().size(); ++i)
    same = same && a.particles().positions()[i] == b.particles().positions()[i] &&
           a.particles().velocities()[i] == b.particles().velocities()[i];
  CHECK(same);
  CHECK(a.time() == b.time());
}

TEST_CASE("surface tension: settings are validated", "[surface_tension]") {
  ps::surface_tension::akinci::settings_type bad;
  bad.calibration = 0;
  CHECK_THROWS_AS(bad.validate(), ps::config_error);
  bad = {};
  bad.paper_adhesion = -1;
  CHECK_THROWS_AS(bad.validate(), ps::config_error);
  bad = {};
  bad.dt_factor = std::numeric_limits<real>::quiet_NaN();
  CHECK_THROWS_AS(bad.validate(), ps::config_error);
  CHECK_NOTHROW(ps::surface_tension::akinci::settings_type{}.validate());
}
