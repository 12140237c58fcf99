// Drying (absorption/evaporation.hpp): a drop on a sealed sheet evaporates and leaves its pigment in a ring.
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <tbb/global_control.h>

#include <fmt/format.h>
#include <catch2/catch.hpp>

#include "absorption/drop_scene.hpp"

namespace ps = paintsph;
using ps::real;
using ps::vec3;

namespace {

// A sealed sheet (no absorption): what leaves the drop goes into the air.
ps::paper_material sealed_sheet() {
  ps::paper_material p = drop_scene::absorbent_paper();
  p.name = "sealed";
  p.capillary_radius = 0;
  return p;
}

ps::fluid_material drying_paint(real rate) {
  ps::fluid_material w = drop_scene::watercolor(real(1e-3));  // viscous enough to stand as a dome
  if (rate > 0) w.parameters.push_back({"evaporation_rate", rate});
  return w;
}

drop_scene::sim_type drying_drop(real rate, ps::absorption::evaporation_settings e = {}, real dx = drop_scene::spacing) {
  ps::absorption::lucas_washburn::settings_type a;
  a.evaporation = e;
  return drop_scene::build(sealed_sheet(), drying_paint(rate), real(0.004), real(0.0045), a, dx);
}

// Pigment 0 per area on the map against the distance from the deposit's centre: mean areal density in the
// outer 20% of the radius over that within 40% of it (the radius from the covered area).
struct ring {
  double radius = 0;  // m
  double outer = 0;   // kg/m^2
  double centre = 0;  // kg/m^2
  [[nodiscard]] double ratio() const { return centre > 0 ? outer / centre : 1e9; }
};

ring measure_ring(const ps::absorption::paper_map& map) {
  const std::size_t k = 0;
  double total = 0, cx = 0, cz = 0, peak = 0;
  const auto centre_of = [&](std::size_t c, double& x, double& z) {
    const auto cols = static_cast<std::size_t>(map.columns());
    x = static_cast<double>(map.origin().x()) + (static_cast<double>(c % cols) + 0.5) * static_cast<double>(map.cell_size());
    z = static_cast<double>(map.origin().y()) + (static_cast<double>(c / cols) + 0.5) * static_cast<double>(map.cell_size());
  };
  for (std::size_t c = 0; c < map.cell_count(); ++c) {
    const double a = map.cell_pigment(c, k);
    double x = 0, z = 0;
    centre_of(c, x, z);
    total += a;
    cx += a * x;
    cz += a * z;
    peak = std::max(peak, a);
  }
  cx /= total;
  cz /= total;
  std::size_t covered = 0;
  for (std::size_t c = 0; c < map.cell_count(); ++c) covered += map.cell_pigment(c, k) > 0.02 * peak ? 1 : 0;
  ring r;
  r.radius = std::sqrt(static_cast<double>(covered) * static_cast<double>(map.cell_area()) / 3.141592653589793);
  double outer = 0, centre = 0;
  std::size_t n_outer = 0, n_centre = 0;
  for (std::size_t c = 0; c < map.cell_count(); ++c) {
    double x = 0, z = 0;
    centre_of(c, x, z);
    const double d = std::hypot(x - cx, z - cz) / r.radius;
    if (d < 0.4) {
      centre += map.cell_pigment(c, k);
      ++n_centre;
    } else if (d >= 0.8 && d <= 1.0) {
      outer += map.cell_pigment(c, k);
      ++n_outer;
    }
  }
  r.outer = outer / static_cast<double>(std::max<std::size_t>(n_outer, 1));
  r.centre = centre / static_cast<double>(std::max<std::size_t>(n_centre, 1));
  return r;
}

// Runs until the drop has dried (or `limit` s); returns the time, s.
double dry(drop_scene::sim_type& sim, double limit) {
  double t = 0;
  while (sim.particles().size() > 0 && t < limit) {
    const ps::step_report r = sim.advance(real(0.01));
    REQUIRE_FALSE(r.non_finite_state);
    t += 0.01;
  }
  return t;
}

}  // namespace

// At 1 mm only: the ring does not converge under refinement (next test, hidden).
TEST_CASE("evaporation: a drying drop leaves a ring of pigment", "[absorption][evaporation][long]") {
  auto sim = drying_drop(real(2e-3));
  const std::size_t n0 = sim.particles().size();
  const double v0 = drop_scene::fluid_volume(sim), p0 = drop_scene::fluid_pigment(sim, 0), q0 = drop_scene::fluid_pigment(sim, 1);
  const double t = dry(sim, 4.0);
  const auto& st = sim.absorption_policy().statistics();
  const auto& map = sim.absorption_policy().map();
  const ring r = measure_ring(map);
  fmt::print(
      "drying drop: {} particles dried in {:.2f} s, deposit radius {:.2f} mm, pigment outer 20% / centre {:.2f} ({:.3e} / {:.3e} kg/m^2), "
      "pigment on the map / in the drop - 1: {:.2e}, {:.2e}\n",
      st.dried, t, r.radius * 1e3, r.ratio(), r.outer, r.centre, map.total_pigment(0) / p0 - 1, map.total_pigment(1) / q0 - 1);
  CHECK(sim.particles().size() == 0);
  CHECK(st.dried == n0);
  CHECK(st.absorbed == 0);
  // Conservation: the liquid went into the air, the pigment onto the paper (map and paper particles).
  CHECK(st.evaporated_volume == Approx(v0).epsilon(1e-5));
  CHECK(map.total_pigment(0) == Approx(p0).epsilon(1e-5));
  CHECK(map.total_pigment(1) == Approx(q0).epsilon(1e-5));
  CHECK(drop_scene::boundary_pigment(sim, 0) == Approx(p0).epsilon(1e-5));
  CHECK(r.ratio() > 1.5);
}

TEST_CASE("evaporation: the ring comes from the replenishing flow, and nothing dries with the rate at 0",
          "[absorption][evaporation][long]") {
  ps::absorption::evaporation_settings still;
  still.max_draw = 0;  // no flow to the contact line: every place dries where it is
  auto sim = drying_drop(real(2e-3), still);
  const std::size_t n_still = sim.particles().size();
  (void)dry(sim, 4.0);
  const ring r = measure_ring(sim.absorption_policy().map());
  fmt::print("drying drop without the replenishing flow: outer 20% / centre {:.2f}, {} of {} particles left after 4 s\n", r.ratio(),
             sim.particles().size(), n_still);
  // (A few particles that sank into the sheet, where the walls fill their gradient, dry slowly: 8 of 280 here.)
  CHECK(sim.particles().size() < n_still / 20);
  CHECK(r.ratio() < 1.2);

  auto wet = drying_drop(0);
  const std::size_t n0 = wet.particles().size();
  const double v0 = drop_scene::fluid_volume(wet);
  for (int f = 0; f < 50; ++f) REQUIRE_FALSE(wet.advance(real(0.01)).non_finite_state);
  CHECK(wet.particles().size() == n0);
  CHECK(wet.absorption_policy().statistics().dried == 0);
  CHECK(wet.absorption_policy().statistics().evaporated_volume == 0);
  CHECK(drop_scene::fluid_volume(wet) == Approx(v0).epsilon(1e-12));
}

// The goal of issue 20: the ring at three spacings. Fails today (docs/validation.md "Drying": 1.80, 5.35, 1.44):
// the flow that refills the contact line reaches about one support radius in from the edge, so what arrives there
// depends on the spacing; a converged ring needs the drop's shape held by surface tension and a pinned contact line.
TEST_CASE("evaporation: a drying drop's ring under refinement", "[absorption][evaporation][.]") {
  for (const real dx : {real(1e-3), real(0.7e-3), real(0.5e-3)}) {
    auto sim = drying_drop(real(2e-3), {}, dx);
    const double t = dry(sim, 4.0);
    const ring r = measure_ring(sim.absorption_policy().map());
    fmt::print("drying drop at {:.2f} mm: {} particles dried in {:.2f} s, deposit radius {:.2f} mm, outer 20% / centre {:.2f}\n", dx * 1e3,
               sim.absorption_policy().statistics().dried, t, r.radius * 1e3, r.ratio());
    CHECK(r.ratio() > 1.5);
  }
}

// The exposure is calibrated on a flat free surface (evaporation.hpp): a film in a tray loses E t A.
TEST_CASE("evaporation: a flat film on a sealed sheet recedes at the material's rate at three spacings",
          "[absorption][evaporation][long]") {
  const real rate = real(1e-3), half = real(6e-3), depth = real(2e-3);
  for (const real dx : {real(1e-3), real(0.75e-3), real(0.5e-3)}) {
    ps::simulation_settings s;
    s.spacing = dx;
    s.max_dt = real(1e-3);
    const real o = half + 3 * dx, top = depth + 4 * dx;
    auto sim = ps::simulation_builder<drop_scene::sim_type::policies_type>{}
                   .settings(s)
                   .add_paper(sealed_sheet(), ps::shapes::box(vec3(-o, -3 * dx, -o), vec3(o, 0, o)))
                   .add_wall(ps::shapes::box(vec3(-o, 0, -o), vec3(o, top, -half)))
                   .add_wall(ps::shapes::box(vec3(-o, 0, half), vec3(o, top, o)))
                   .add_wall(ps::shapes::box(vec3(-o, 0, -half), vec3(-half, top, half)))
                   .add_wall(ps::shapes::box(vec3(half, 0, -half), vec3(o, top, half)))
                   .add_fluid(drying_paint(rate), ps::shapes::box(vec3(-half, 0, -half), vec3(half, depth, half)))
                   .build();
    for (int f = 0; f < 5; ++f) (void)sim.advance(real(0.01));  // settle
    const double e0 = sim.absorption_policy().statistics().evaporated_volume;
    for (int f = 0; f < 15; ++f) REQUIRE_FALSE(sim.advance(real(0.01)).non_finite_state);
    const double lost = sim.absorption_policy().statistics().evaporated_volume - e0;
    const double expected = static_cast<double>(rate) * 0.15 * 4 * static_cast<double>(half * half);  // E t A
    fmt::print("flat film at {:.2f} mm: {:.3e} m^3 evaporated in 0.15 s, E t A = {:.3e} m^3 (ratio {:.3f})\n", dx * 1e3, lost, expected,
               lost / expected);
    CHECK(lost / expected > 0.85);
    CHECK(lost / expected < 1.15);
  }
}

TEST_CASE("evaporation results are bitwise identical for 1 and 2 threads", "[absorption][evaporation][threads]") {
  auto once = [](std::size_t threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    auto sim = drying_drop(real(1e-2), {}, real(1.5e-3));
    for (int f = 0; f < 15; ++f) (void)sim.advance(real(0.01));  // part way: some particles dried
    const auto& p = sim.particles();
    std::vector<real> state(p.masses().begin(), p.masses().end());
    state.insert(state.end(), p.concentrations().begin(), p.concentrations().end());
    state.insert(state.end(), sim.absorption_policy().map().pigment().begin(), sim.absorption_policy().map().pigment().end());
    return std::pair{state, sim.absorption_policy().statistics().dried};
  };
  const auto [a, na] = once(1);
  const auto [b, nb] = once(2);
  fmt::print("evaporation determinism: {} particles dried in 0.15 s with 1 thread, {} with 2\n", na, nb);
  CHECK(na > 0);
  CHECK(na == nb);
  REQUIRE(a.size() == b.size());
  CHECK(std::equal(a.begin(), a.end(), b.begin()));
}

TEST_CASE("evaporation settings are validated", "[absorption][evaporation]") {
  ps::absorption::evaporation_settings e;
  e.max_draw = real(1.5);
  CHECK_THROWS_WITH(e.validate(), Catch::Contains("absorption.evaporation.max_draw"));
  e = {};
  e.remove_fraction = 0;
  CHECK_THROWS_WITH(e.validate(), Catch::Contains("absorption.evaporation.remove_fraction"));
  ps::fluid_material w = drying_paint(real(0.5));  // over the declared 0.01 m/s
  CHECK_THROWS_WITH(drop_scene::build(sealed_sheet(), w), Catch::Contains("evaporation_rate"));
}
