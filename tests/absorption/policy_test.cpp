// absorption::lucas_washburn::apply() on a hand-made step context: one liquid particle resting on a sheet
// (the front under it belongs to the paper; the particle drains into it).
#include <cmath>
#include <cstdint>
#include <vector>

#include <fmt/format.h>
#include <catch2/catch.hpp>

#include <paintsph/absorption/lucas_washburn.hpp>
#include <paintsph/testing/policy_harness.hpp>

namespace ps = paintsph;
namespace ab = paintsph::absorption;
using ps::real;
using ps::vec3;

namespace {

constexpr real s = real(1e-3);

// A 7 x 2 x 7 sheet of paper particles (top layer centred at y = -s/2) and one liquid particle at (0, s/2, 0), on
// the library's testing::policy_harness. The analytic answers below take a particle of exactly s^3 of liquid over
// paper particles of s^3, so those two are set after refresh().
struct contact_scene : ps::testing::policy_harness<> {
  contact_scene() : policy_harness(s, 2) {
    add_material(ps::fluid_material{});
    ps::paper_material paper;
    paper.capillary_radius = real(1e-6);
    paper.thickness = real(0.01);
    paper.porosity = real(0.5);
    add_paper(paper);
    for (int y = 0; y < 2; ++y)
      for (int z = -3; z <= 3; ++z)
        for (int x = -3; x <= 3; ++x) add_boundary(vec3(real(x) * s, -(real(y) + real(0.5)) * s, real(z) * s), ps::boundary_kind::paper, 0);
    const std::size_t i = add_fluid(vec3(0, real(0.5) * s, 0), 0);
    fluid.concentration(i)[0] = real(0.1);
    fluid.concentration(i)[1] = real(0.02);
    refresh();
    for (real& v : boundary.volumes) v = s * s * s;
    fluid.masses()[i] = 1000 * s * s * s;
    fluid.pressures()[i] = real(50);
  }
  /// The context of a sub-step of dt under gravity.
  context_type contact(real dt) { return context(dt, 0, vec3(0, real(-9.81), 0)); }
  double rate() const {
    ab::washburn_params w;
    w.radius = static_cast<double>(papers[0].capillary_radius);
    w.slip = static_cast<double>(papers[0].slip);
    w.contact_angle = static_cast<double>(papers[0].contact_angle);
    w.surface_tension = static_cast<double>(materials[0].surface_tension);
    w.viscosity = static_cast<double>(materials[0].dynamic_viscosity);
    return ab::washburn_rate(w);
  }
};

// Runs `steps` sub-steps of dt (stops at the first removal); returns the steps taken. The footprint is the
// particle's own area (no smoothing), so the cell under the lone particle is fully covered, and no wicking.
int run(contact_scene& sc, ab::lucas_washburn& policy, int steps, real dt) {
  policy.settings.footprint = 1;
  policy.settings.wicking = 0;  // the law under the particle alone
  auto ctx = sc.contact(dt);
  for (int k = 0; k < steps; ++k) {
    policy.apply(ctx);
    if (sc.remove[0] != 0) return k + 1;
  }
  return steps;
}

}  // namespace

TEST_CASE("lucas_washburn policy advances a single contact by the analytic Washburn law", "[absorption]") {
  contact_scene sc;
  sc.papers[0].slip = real(2e-7);
  sc.papers[0].contact_angle = real(0.3);
  ab::lucas_washburn policy;
  policy.settings.hydrostatic = ab::hydrostatic_model::none;
  const real dt = real(1e-4);
  REQUIRE(run(sc, policy, 500, dt) == 500);  // 0.05 s, below the absorption threshold
  const double l = static_cast<double>(sc.fluid.penetrations()[0]);
  const double exact = ab::washburn_length(static_cast<double>(policy.settings.initial_penetration), sc.rate(), 0.05);
  fmt::print("policy single contact: l(0.05 s) = {:.5f} mm, analytic {:.5f} mm, rel. error {:.2e}\n", l * 1e3, exact * 1e3,
             std::abs(l - exact) / exact);
  CHECK(std::abs(l - exact) / exact < 1e-4);
  CHECK(policy.statistics().contacts == 1);
  CHECK(policy.statistics().absorbing == 1);
  // The particle has been charged what the front under it drew in: absorbed_volumes() = porosity * cell area * l
  CHECK(static_cast<double>(sc.fluid.absorbed_volumes()[0]) == Approx(0.5 * 1e-6 * l).epsilon(1e-4));  // summed in float
}

TEST_CASE("lucas_washburn policy adds the hydrostatic pressure and the absorbency texture", "[absorption]") {
  const real dt = real(1e-4);
  contact_scene plain;
  ab::lucas_washburn p0;
  p0.settings.hydrostatic = ab::hydrostatic_model::none;
  run(plain, p0, 500, dt);
  contact_scene pressed;  // the particle's pressure (50 Pa) is below the cap rho0 |g| max_column, so P_h = 50 Pa
  ab::lucas_washburn p1;
  run(pressed, p1, 500, dt);
  contact_scene grained;  // a uniform texture of 0.25 quarters d(l^2)/dt
  grained.papers[0].absorbency = {real(0.25)};
  grained.papers[0].absorbency_columns = 1;
  ab::lucas_washburn p2;
  p2.settings.hydrostatic = ab::hydrostatic_model::none;
  run(grained, p2, 500, dt);
  const double l0 = 1e-6, t = 0.05;
  const double pc = 2 * 0.0728 / 1e-6;
  const double l_plain = static_cast<double>(plain.fluid.penetrations()[0]);
  const double l_pressed = static_cast<double>(pressed.fluid.penetrations()[0]);
  const double l_grained = static_cast<double>(grained.fluid.penetrations()[0]);
  CHECK(l_plain == Approx(ab::washburn_length(l0, plain.rate(), t)).epsilon(1e-4));
  CHECK(l_pressed == Approx(ab::washburn_length(l0, plain.rate() * (pc + 50) / pc, t)).epsilon(1e-4));
  CHECK(l_grained == Approx(ab::washburn_length(l0, 0.25 * plain.rate(), t)).epsilon(1e-4));

  contact_scene sealed;  // absorbency 0: a sealed spot neither absorbs nor takes pigment
  sealed.papers[0].absorbency = {real(0)};
  sealed.papers[0].absorbency_columns = 1;
  ab::lucas_washburn p3;
  run(sealed, p3, 100, dt);
  CHECK(sealed.fluid.penetrations()[0] == 0);
  CHECK(p3.statistics().deposited_pigment == 0);
}

TEST_CASE("lucas_washburn policy absorbs a particle when its pores hold its absorbable volume", "[absorption]") {
  contact_scene sc;
  sc.papers[0].capillary_radius = real(1e-5);
  sc.materials[0].absorbable_fraction = real(0.8);
  ab::lucas_washburn policy;
  policy.settings.hydrostatic = ab::hydrostatic_model::none;
  policy.settings.deposition_rate = 0;
  const real dt = real(1e-4);
  const int steps = run(sc, policy, 100000, dt);
  REQUIRE(sc.remove[0] == 1);
  // Threshold l* = f V^(1/3) / porosity = 0.8 * 1 mm / 0.5 = 1.6 mm, reached at t* = (l*^2 - l0^2) / k.
  const double l_star = 0.8e-3 / 0.5, t_star = (l_star * l_star - 1e-12) / sc.rate();
  fmt::print("policy absorption: removed after {} steps ({:.4f} s), threshold time {:.4f} s, l = {:.4f} mm\n", steps,
             steps * static_cast<double>(dt), t_star, static_cast<double>(sc.fluid.penetrations()[0]) * 1e3);
  CHECK(std::abs(steps * static_cast<double>(dt) - t_star) <= static_cast<double>(dt) * 1.0001);
  CHECK(static_cast<double>(sc.fluid.penetrations()[0]) >= l_star * (1 - 1e-5));
  // Everything went to the paper: pigment on the surface, 80% of the volume into the sheet, 20% residue.
  const auto& map = policy.map();
  const double m = 1e-6, v = 1e-9;
  CHECK(map.total_pigment(0) == Approx(m * 0.1).epsilon(1e-5));
  CHECK(map.total_pigment(1) == Approx(m * 0.02).epsilon(1e-5));
  CHECK(map.total_wetness_volume() == Approx(0.8 * v).epsilon(1e-5));
  CHECK(map.total_residue_volume() == Approx(0.2 * v).epsilon(1e-5));
  double deposited = 0, wet = 0;
  for (std::size_t k = 0; k < sc.boundary.size(); ++k) {
    deposited += static_cast<double>(sc.boundary.deposited[2 * k]);
    wet += static_cast<double>(sc.boundary.wetness[k]);
  }
  CHECK(deposited == Approx(m * 0.1).epsilon(1e-5));
  CHECK(wet == Approx(0.8 * v).epsilon(1e-5));
  CHECK(sc.fluid.concentration(0)[0] == 0);
  CHECK(policy.statistics().absorbed == 1);
}

TEST_CASE("lucas_washburn policy stops absorbing where the sheet is saturated", "[absorption]") {
  contact_scene sc;
  ab::lucas_washburn policy;
  policy.settings.wicking = 0;
  run(sc, policy, 1, real(1e-4));  // sets up the map
  REQUIRE(sc.fluid.absorbed_volumes()[0] > 0);
  const real drained = sc.fluid.absorbed_volumes()[0], mass = sc.fluid.masses()[0];
  // Fill the pores around the particle: porosity * thickness = 5 mm of liquid per area.
  const auto& spec = policy.map().spec();
  for (int iv = 0; iv < spec.rows; ++iv)
    for (int iu = 0; iu < spec.columns; ++iu) {
      const real x = spec.origin.x() + (real(iu) + real(0.5)) * spec.cell, z = spec.origin.y() + (real(iv) + real(0.5)) * spec.cell;
      policy.map().add_wetness(x, z, 0.51 * 0.01 * static_cast<double>(spec.cell * spec.cell));
    }
  run(sc, policy, 100, real(1e-4));
  CHECK(policy.sheet().penetration(policy.map().cell_of(0, 0)) >= 0.01);  // the front is at the back of the sheet
  CHECK(sc.fluid.absorbed_volumes()[0] == drained);
  CHECK(sc.fluid.masses()[0] == mass);
  policy.settings.saturation = false;
  run(sc, policy, 1, real(1e-4));
  CHECK(sc.fluid.absorbed_volumes()[0] > drained);
}

TEST_CASE("paper map deposits conserve and clamp to the border", "[absorption]") {
  ab::paper_map map(ab::paper_map_spec::covering(vec3(-real(0.01), 0, -real(0.005)), vec3(real(0.01), 0, real(0.005)), real(1e-3), 0), 2);
  CHECK(map.columns() == 20);
  CHECK(map.rows() == 10);
  map.deposit_pigment(real(0.0013), real(-0.0021), 0, 1e-6);
  map.deposit_pigment(real(0.5), real(0.5), 1, 2e-6);  // far outside: clamped onto the corner
  map.add_wetness(real(-0.0099), real(0.0049), 3e-9);
  map.deposit_residue(0, 0, 4e-10);
  CHECK(map.total_pigment(0) == Approx(1e-6).epsilon(1e-6));
  CHECK(map.total_pigment(1) == Approx(2e-6).epsilon(1e-6));
  CHECK(map.total_wetness_volume() == Approx(3e-9).epsilon(1e-6));
  CHECK(map.total_residue_volume() == Approx(4e-10).epsilon(1e-6));
  CHECK(static_cast<double>(map.pigment()[map.index(19, 9) * 2 + 1]) * 1e-6 == Approx(2e-6).epsilon(1e-6));
  CHECK(map.cell_of(real(-1), real(-1)) == map.index(0, 0));
  CHECK(map.pigment().size() == 200 * 2);
  map.clear();
  CHECK(map.total_pigment(0) == 0);
  CHECK_THROWS_AS(ab::paper_map(ab::paper_map_spec{}, 1), ps::config_error);
}

TEST_CASE("paper material absorbency texture is tiled and validated", "[absorption]") {
  ps::paper_material p;
  p.absorbency = {1, 2, 3, 4, 5, 6};
  p.absorbency_columns = 3;
  p.absorbency_cell = real(1e-3);
  CHECK(p.absorbency_at(real(0.0005), real(0.0005)) == 1);
  CHECK(p.absorbency_at(real(0.0025), real(0.0015)) == 6);
  CHECK(p.absorbency_at(real(-0.0005), real(0.0005)) == 3);  // tiled: x = -0.5 mm is column 2
  CHECK(p.absorbency_at(real(0.0035), real(0.0025)) == 1);   // period 3 x 2 cells
  CHECK_NOTHROW(p.validate("paper"));
  p.absorbency_columns = 4;
  CHECK_THROWS_AS(p.validate("paper"), ps::config_error);
  p.absorbency_columns = 3;
  p.absorbency[2] = real(-1);
  CHECK_THROWS_AS(p.validate("paper"), ps::config_error);
  ps::paper_material q;
  CHECK(q.absorbency_at(1, 2) == 1);
  q.capillary_radius = real(-1e-6);
  CHECK_THROWS_AS(q.validate("paper"), ps::config_error);
  ps::fluid_material f;
  f.absorbable_fraction = real(1.5);
  CHECK_THROWS_AS(f.validate("fluid"), ps::config_error);
  ab::lucas_washburn::settings_type a;
  a.initial_penetration = 0;
  CHECK_THROWS_AS(a.validate(), ps::config_error);
}
