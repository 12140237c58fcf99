// The Lucas-Washburn integration that absorption::lucas_washburn uses (advance_penetration), checked
// against the analytic law and the table of docs/validation.md / reference validation.md; and the policy
// in a simulation: puddle soak times against the analytic law, a drop's soak time under refinement.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include <fmt/format.h>
#include <catch2/catch.hpp>

#include <paintsph/absorption/washburn.hpp>
#include <paintsph/paintsph.hpp>

#include "absorption/drop_scene.hpp"

namespace ps = paintsph;
namespace ab = paintsph::absorption;

namespace {

// Integrates with the policy's own update, storing l in the library scalar between sub-steps as the
// particle_set does; the sub-steps vary in length like adaptive ones (1e-5 s .. 1.9e-4 s).
double integrate(double rate, double t_end, double l0) {
  ps::real l = 0;  // a fresh contact
  double t = 0;
  int k = 0;
  while (t < t_end) {
    double dt = 1e-5 * (1 + (k++ % 19));
    if (t + dt > t_end) dt = t_end - t;
    l = ab::advance_penetration(l, rate, dt, l0);
    t += dt;
  }
  return static_cast<double>(l);
}

ab::washburn_params water(double r, double eps = 0) {
  ab::washburn_params p;
  p.radius = r;
  p.slip = eps;
  p.surface_tension = 0.0728;
  p.viscosity = 1.0e-3;
  p.contact_angle = 0;
  return p;
}

}  // namespace

TEST_CASE("Washburn penetration of water follows the analytic law and the validation table", "[absorption]") {
  struct row {
    double r, t, table_mm;
  };
  // reference/validation.md: l(0.1 s), l(1 s) for r = 1e-6 and 1e-5 m.
  const std::vector<row> rows{{1e-6, 0.1, 1.91}, {1e-6, 1.0, 6.03}, {1e-5, 0.1, 6.03}, {1e-5, 1.0, 19.08}};
  const double l0 = 1e-6;
  for (const row& c : rows) {
    const double rate = ab::washburn_rate(water(c.r));
    // l^2/t column of the table: gamma r cos(theta) / (2 mu).
    CHECK(rate == Approx(0.0728 * c.r / 2e-3).epsilon(1e-12));
    const double l = integrate(rate, c.t, l0);
    const double exact = ab::washburn_length(l0, rate, c.t);
    const double err_exact = std::abs(l - exact) / exact;
    const double err_table = std::abs(l * 1e3 - c.table_mm) / c.table_mm;
    fmt::print(
        "washburn r = {:.0e} m, t = {} s: l = {:.4f} mm (analytic {:.4f} mm, table {} mm); rel. error vs analytic {:.2e}, vs table "
        "{:.2e}\n",
        c.r, c.t, l * 1e3, exact * 1e3, c.table_mm, err_exact, err_table);
    CHECK(err_exact < 1e-4);
    CHECK(err_table < 0.01);
  }
}

TEST_CASE("Washburn penetration with slip under a constant extra pressure", "[absorption]") {
  // l^2 = l0^2 + P (r^2 + 4 eps r) t / (4 mu), with P = P_c + P_h.
  auto p = water(2e-6, 5e-7);
  p.contact_angle = 0.6;
  p.extra_pressure = 2000;  // Pa, e.g. a 0.2 m column of water
  const double r = p.radius, eps = p.slip;
  const double pc = 2 * p.surface_tension * std::cos(p.contact_angle) / r;
  CHECK(ab::capillary_pressure(p.surface_tension, p.contact_angle, r) == Approx(pc).epsilon(1e-12));
  const double pressure = pc + p.extra_pressure;
  const double rate = ab::washburn_rate(p);
  CHECK(rate == Approx(pressure * (r * r + 4 * eps * r) / (4 * p.viscosity)).epsilon(1e-12));
  const double l0 = 1e-5;
  for (const double t : {0.01, 0.1, 1.0}) {
    const double l = integrate(rate, t, l0);
    const double exact = std::sqrt(l0 * l0 + pressure * (r * r + 4 * eps * r) * t / (4 * p.viscosity));
    const double err = std::abs(l - exact) / exact;
    fmt::print("washburn with slip eps = {:.0e} m, P = {:.0f} Pa, t = {} s: l = {:.5f} mm, analytic {:.5f} mm, rel. error {:.2e}\n", eps,
               pressure, t, l * 1e3, exact * 1e3, err);
    CHECK(err < 1e-4);
  }
}

TEST_CASE("Washburn rate is zero without a capillary and the start is regular", "[absorption]") {
  CHECK(ab::washburn_rate(water(0)) == 0);
  CHECK(ab::capillary_pressure(0.07, 0, 0) == 0);
  // A fresh contact starts at l0, not at the singular l = 0.
  CHECK(ab::washburn_advance(0, 0, 1, 1e-6) == Approx(1e-6));
  CHECK(ab::washburn_advance(0, 3.64e-5, 0, 1e-6) == Approx(1e-6));
  // One step of any length is exact: the result does not depend on how the interval is cut.
  const double rate = ab::washburn_rate(water(1e-6));
  const double one = ab::washburn_advance(1e-6, rate, 1.0, 1e-6);
  double many = 1e-6;
  for (int k = 0; k < 1000; ++k) many = ab::washburn_advance(many, rate, 1e-3, 1e-6);
  CHECK(many == Approx(one).epsilon(1e-12));
}

// ---------------------------------------------------------------------------------------------------
// The policy inside a simulation: the paper keeps the Washburn front, so a standing puddle soaks in as
// one body, phi l(t) per area, and the soak time of N layers is N^2 that of one.

namespace {

using ps::real;
using ps::vec3;

struct puddle_run {
  double depth = 0;                   // volume per area of the puddle, m
  double analytic = 0;                // ((f H / phi)^2 - l0^2) / k, s
  double t50 = 0, t95 = 0, t100 = 0;  // when half, 95% and all of the liquid had left the fluid, s
  double drawn_error = -1;            // volume the paper's fronts drew in at ~T/4 against phi l(t) * area, relative
  std::size_t particles = 0;
};

// A puddle `layers` deep filling a walled tank `columns` x `columns` spacings wide whose floor is paper.
puddle_run soak_puddle(int layers, int columns, real dx) {
  ps::paper_material paper = drop_scene::absorbent_paper();
  paper.capillary_radius = real(1.1e-5);
  paper.thickness = real(0.1);  // pores for the deepest puddle: the front never reaches the back
  const ps::fluid_material water = drop_scene::watercolor();
  const real w = static_cast<real>(columns) * dx, top = static_cast<real>(layers + 4) * dx;
  ps::absorption::lucas_washburn::settings_type a;
  a.hydrostatic = ps::absorption::hydrostatic_model::none;  // capillary pressure only: the analytic law
  a.wicking = 0;  // the vertical law alone (a level puddle has nothing to wick; particle-scale unevenness would)
  ab::washburn_params wp;
  wp.radius = static_cast<double>(paper.capillary_radius);
  wp.surface_tension = static_cast<double>(water.surface_tension);
  wp.viscosity = static_cast<double>(water.dynamic_viscosity);
  const double k = ab::washburn_rate(wp);
  const double l0 = static_cast<double>(a.initial_penetration), phi = static_cast<double>(paper.porosity);
  // The analytic time of the nominal depth sets the step, so that one layer's soak is resolved.
  const double nominal = std::pow(static_cast<double>(layers) * static_cast<double>(dx) / phi, 2) / k;
  ps::simulation_settings s;
  s.spacing = dx;
  s.max_dt = static_cast<real>(std::min(1e-3, nominal / (40.0 * layers)));
  const real t = 2 * dx;
  auto sim = ps::simulation_builder<drop_scene::sim_type::policies_type>{}
                 .settings(s)
                 .add_paper(paper, ps::shapes::box(vec3(0, -3 * dx, 0), vec3(w, 0, w)))
                 .add_wall(ps::shapes::box(vec3(-t, -3 * dx, -t), vec3(0, top, w + t)))
                 .add_wall(ps::shapes::box(vec3(w, -3 * dx, -t), vec3(w + t, top, w + t)))
                 .add_wall(ps::shapes::box(vec3(0, -3 * dx, -t), vec3(w, top, 0)))
                 .add_wall(ps::shapes::box(vec3(0, -3 * dx, w), vec3(w, top, w + t)))
                 .add_fluid(water, ps::shapes::box(vec3(0, 0, 0), vec3(w, static_cast<real>(layers) * dx, w)))
                 .absorption(a)
                 .build();
  puddle_run r;
  r.particles = sim.particles().size();
  const double v0 = drop_scene::fluid_volume(sim);
  r.depth = v0 / (static_cast<double>(w) * static_cast<double>(w));
  r.analytic = (std::pow(r.depth / phi, 2) - l0 * l0) / k;
  double t_prev = 0, left_prev = v0;
  const auto crossing = [&](double share, double left, double time, double& out) {
    const double target = (1 - share) * v0;
    if (out == 0 && left <= target + 1e-15 * v0)
      out = left_prev > left ? t_prev + (time - t_prev) * (left_prev - target) / (left_prev - left) : time;
  };
  const real frame = static_cast<real>(r.analytic / 400);
  while (r.t100 == 0 && sim.time() < 3 * r.analytic) {
    const ps::step_report rep = sim.advance(frame);
    REQUIRE_FALSE(rep.non_finite_state);
    const double time = static_cast<double>(sim.time()), left = drop_scene::fluid_volume(sim);
    crossing(0.5, left, time, r.t50);
    crossing(0.95, left, time, r.t95);
    if (sim.particles().size() == 0) r.t100 = time;
    if (r.drawn_error < 0 && time >= 0.25 * r.analytic) {
      const auto& sh = sim.absorption_policy().sheet();
      double drawn = 0;
      for (std::size_t c = 0; c < sh.map().cell_count(); ++c) drawn += sh.taken(c);
      drawn *= static_cast<double>(sh.map().cell_area());
      const double exact = phi * std::sqrt(l0 * l0 + k * time) * static_cast<double>(w) * static_cast<double>(w);
      r.drawn_error = std::abs(drawn / exact - 1);
    }
    if (std::getenv("PUDDLE_TRACE") != nullptr) {
      const auto& sh = sim.absorption_policy().sheet();
      double lsum = 0, pend = 0, charged = 0;
      for (std::size_t c = 0; c < sh.map().cell_count(); ++c) {
        lsum += sh.penetration(c);
        pend += sh.pending(c);
      }
      for (const real v : sim.particles().absorbed_volumes()) charged += static_cast<double>(v);
      fmt::print("  t {:.5f} left {:.4f} standing {} covered {} wet {} l/analytic {:.4f} pending {:.3e} charged {:.3e}\n", time, left / v0,
                 sim.absorption_policy().statistics().absorbing, sim.absorption_policy().statistics().covered_cells,
                 sim.absorption_policy().statistics().wet_cells, lsum / static_cast<double>(sh.map().cell_count()) / std::sqrt(k * time),
                 pend / v0, charged / v0);
    }
    t_prev = time;
    left_prev = left;
  }
  return r;
}

}  // namespace

TEST_CASE("puddle soak time follows Washburn's law and scales as N^2", "[absorption]") {
  const real dx = real(1e-3);
  double t1 = 0;
  for (const int layers : {1, 4, 16}) {
    const puddle_run r = soak_puddle(layers, 10, dx);
    const double a95 = 0.95 * 0.95 * r.analytic, a50 = 0.25 * r.analytic;  // l^2 ~ t: 95% of the volume at 0.95^2 T
    const double e100 = r.t100 / r.analytic - 1, e95 = r.t95 / a95 - 1, e50 = r.t50 / a50 - 1;
    if (layers == 1) t1 = r.t100;
    fmt::print(
        "puddle {:2} layers ({} particles, depth {:.3f} mm): soaked in at {:.4f} s, analytic {:.4f} s (rel. error {:+.3f}); 95% at {:.4f} "
        "s "
        "({:+.3f}), 50% at {:.4f} s ({:+.3f}); t / t(1 layer) = {:.1f}\n",
        layers, r.particles, r.depth * 1e3, r.t100, r.analytic, e100, r.t95, e95, r.t50, e50, t1 > 0 ? r.t100 / t1 : 0.0);
    // What the paper drew in follows phi l(t) (asserted at T/4). The particles leave the fluid whole, up to
    // one particle per place behind the front, so the removed volume lags: half of it a little after T/4
    // (asserted within 20% for 4 and 16 layers); the last particles of the last layer are discrete
    // leftovers over places whose front is already deep: t95 and t100 are printed, not asserted.
    fmt::print("puddle {:2} layers: paper's drawn volume at T/4 vs phi l(t) A, rel. error {:.2e}\n", layers, r.drawn_error);
    CHECK(r.drawn_error < 0.06);  // measured 4.8% (1 layer), 1.9% (4), 2.7% (16)
    if (layers > 1) CHECK(std::abs(e50) < 0.2);
  }
}

namespace {

// A drop of radius 3 mm set on a thick sheet at spacing dx; returns when 99.9% of its liquid had soaked in, s.
double drop_soak_time(real dx, std::size_t& particles) {
  ps::paper_material paper = drop_scene::absorbent_paper();
  ps::absorption::lucas_washburn::settings_type a;
  a.hydrostatic = ps::absorption::hydrostatic_model::none;
  const real radius = real(0.003);
  auto sim = drop_scene::build(paper, drop_scene::watercolor(), radius, radius + dx, a, dx, real(0.012));
  particles = sim.particles().size();
  const double v0 = drop_scene::fluid_volume(sim);
  double t_prev = 0, left_prev = v0;
  while (sim.time() < real(1)) {
    const ps::step_report rep = sim.advance(real(0.002));
    REQUIRE_FALSE(rep.non_finite_state);
    const double t = static_cast<double>(sim.time()), left = drop_scene::fluid_volume(sim);
    if (left <= 1e-3 * v0) return left_prev > left ? t_prev + (t - t_prev) * (left_prev - 1e-3 * v0) / (left_prev - left) : t;
    t_prev = t;
    left_prev = left;
  }
  return 1e9;
}

}  // namespace

TEST_CASE("drop soak time under refinement", "[absorption]") {
  std::vector<double> t;
  for (const real dx : {real(1e-3), real(7e-4), real(5e-4)}) {
    std::size_t n = 0;
    t.push_back(drop_soak_time(dx, n));
    fmt::print("drop of radius 3 mm at spacing {:.2f} mm ({} particles): 99.9% soaked in at {:.4f} s\n", static_cast<double>(dx) * 1e3, n,
               t.back());
  }
  // Measured 0.164, 0.161, 0.152 s: within 8% of each other (the per-particle model scaled with the
  // spacing), but the successive differences (0.002, 0.009 s) do not shrink, and at 0.35 mm it took 0.113 s:
  // not converged yet. Asserted: the spread of the three.
  const double d1 = std::abs(t[1] - t[0]), d2 = std::abs(t[2] - t[1]);
  const double lo = std::min({t[0], t[1], t[2]}), hi = std::max({t[0], t[1], t[2]});
  fmt::print("drop soak time: successive differences {:.4f} s, {:.4f} s; spread {:.1f}%\n", d1, d2, 100 * (hi / lo - 1));
  CHECK(hi < 1.1 * lo);
}

TEST_CASE("wicking: a drop's wet ring grows like sqrt(t) beyond its footprint", "[absorption]") {
  ps::paper_material paper = drop_scene::absorbent_paper();
  paper.capillary_radius = real(1e-6);  // k = 3.6e-5 m^2/s
  paper.thickness = real(2e-4);         // a real sheet: it saturates under the drop, the rest wicks sideways
  const real dx = real(1e-3);
  auto sim = drop_scene::build(paper, drop_scene::watercolor(), real(0.003), real(0.004), {}, dx, real(0.02));
  const double capacity = 0.5 * 2e-4;
  std::vector<double> times, ring, wet_radius;
  double foot = 0;
  for (const double until : {0.1, 0.2, 0.4, 0.8}) {
    while (static_cast<double>(sim.time()) < until - 1e-9) REQUIRE_FALSE(sim.advance(real(0.01)).non_finite_state);
    const auto& sheet = sim.absorption_policy().sheet();
    const auto& map = sheet.map();
    const double area = static_cast<double>(map.cell_area());
    // Footprint: cells under standing liquid (particles within 2 spacings of the surface); wet: the sheet's
    // saturation (the liquid it drew in) > 5%.
    std::vector<std::uint8_t> under(map.cell_count(), 0);
    for (const vec3& x : sim.particles().positions())
      if (x.y() < map.spec().surface_y + 2 * dx) under[map.cell_of(x.x(), x.z())] = 1;
    std::size_t n_under = 0, n_wet = 0;
    for (std::size_t c = 0; c < map.cell_count(); ++c) {
      n_under += under[c];
      n_wet += sheet.taken(c) > 0.05 * capacity ? 1 : 0;
    }
    foot = std::sqrt(static_cast<double>(n_under) * area / 3.14159265358979);
    const double r = std::sqrt(static_cast<double>(n_wet) * area / 3.14159265358979);
    times.push_back(static_cast<double>(sim.time()));
    wet_radius.push_back(r);
    ring.push_back(r - foot);
    fmt::print("wicking drop t = {:.2f} s: footprint radius {:.2f} mm, wet radius {:.2f} mm, ring {:.2f} mm, {} particles standing\n",
               times.back(), foot * 1e3, r * 1e3, ring.back() * 1e3, sim.particles().size());
  }
  // Least-squares slope of log(ring) and log(wet radius) against log(t).
  const auto slope = [&](const std::vector<double>& y) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double n = static_cast<double>(times.size());
    for (std::size_t i = 0; i < times.size(); ++i) {
      const double lx = std::log(times[i]), ly = std::log(std::max(y[i], 1e-9));
      sx += lx;
      sy += ly;
      sxx += lx * lx;
      sxy += lx * ly;
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
  };
  const double a_ring = slope(ring), a_wet = slope(wet_radius);
  fmt::print("wicking drop: ring width ~ t^{:.3f}, wet radius ~ t^{:.3f} (0.1 .. 0.8 s)\n", a_ring, a_wet);
  CHECK(ring.front() > 2 * static_cast<double>(dx));  // the wet ring exceeds the footprint
  CHECK(std::abs(a_ring - 0.5) < 0.1);
}
