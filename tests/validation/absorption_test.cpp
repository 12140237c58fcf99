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
  double depth = 0;     // volume per area of the puddle, m
  double analytic = 0;  // T = ((f H / phi)^2 - l0^2) / k: when the paper has drawn the whole puddle, s
  // When the paper's fronts had drawn 50% and 90% of the puddle (the liquid that entered the paper), s.
  double drawn50 = 0, drawn90 = 0;
  // When 50% and 90% of the liquid had left the fluid (particles removed whole), and when the last particle left, s.
  double left50 = 0, left90 = 0, last = 0;
  double max_lag = 0;             // largest (drawn - left) volume over the run, in layers of particles (f V per column)
  double k = 0, phi = 0, l0 = 0;  // the sheet's d(l^2)/dt (m^2/s), porosity, start of a dry front (m)
  std::size_t particles = 0;
};

// Analytic time at which the front has drawn the share `q` of depth H: phi l = q f H.
double washburn_time(double q, double depth, double phi, double l0, double k) { return (std::pow(q * depth / phi, 2) - l0 * l0) / k; }

// A puddle `layers` deep filling a walled tank `columns` x `columns` spacings wide whose floor is paper.
puddle_run soak_puddle(int layers, int columns, real dx, ps::absorption::lucas_washburn::settings_type a = {}) {
  ps::paper_material paper = drop_scene::absorbent_paper();
  paper.capillary_radius = real(1.1e-5);
  paper.thickness = real(0.1);  // pores for the deepest puddle: the front never reaches the back
  const ps::fluid_material water = drop_scene::watercolor();
  const real w = static_cast<real>(columns) * dx, top = static_cast<real>(layers + 4) * dx;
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
  const double v0 = drop_scene::fluid_volume(sim), area = static_cast<double>(w) * static_cast<double>(w);
  r.depth = v0 / area;
  r.analytic = washburn_time(1, r.depth, phi, l0, k);
  r.k = k;
  r.phi = phi;
  r.l0 = l0;
  const double layer = v0 / static_cast<double>(layers);
  double t_prev = 0, left_prev = 0, drawn_prev = 0;
  // Linear interpolation of the first crossing of `share` of v0 by a rising measure.
  const auto crossing = [&](double share, double before, double now, double time, double& out) {
    const double target = share * v0;
    if (out == 0 && now >= target * (1 - 1e-12)) out = now > before ? t_prev + (time - t_prev) * (target - before) / (now - before) : time;
  };
  const real frame = static_cast<real>(r.analytic / 400);
  const bool trace = std::getenv("PUDDLE_TRACE") != nullptr;
  int frames = 0;
  while (r.last == 0 && sim.time() < 3 * r.analytic) {
    const ps::step_report rep = sim.advance(frame);
    REQUIRE_FALSE(rep.non_finite_state);
    ++frames;
    const double time = static_cast<double>(sim.time());
    const double left = v0 - drop_scene::fluid_volume(sim);
    const auto& sh = sim.absorption_policy().sheet();
    double drawn = 0;
    for (std::size_t c = 0; c < sh.map().cell_count(); ++c) drawn += sh.taken(c);
    drawn *= static_cast<double>(sh.map().cell_area());
    crossing(0.5, drawn_prev, drawn, time, r.drawn50);
    crossing(0.9, drawn_prev, drawn, time, r.drawn90);
    crossing(0.5, left_prev, left, time, r.left50);
    crossing(0.9, left_prev, left, time, r.left90);
    r.max_lag = std::max(r.max_lag, (drawn - left) / layer);
    if (sim.particles().size() == 0) r.last = time;
    if (trace && frames % 10 == 0) {
      double ymin = 1, charged = 0;
      for (const vec3& x : sim.particles().positions()) ymin = std::min(ymin, static_cast<double>(x.y()));
      for (const real v : sim.particles().absorbed_volumes()) charged += static_cast<double>(v);
      const double exact = phi * std::sqrt(l0 * l0 + k * time) * area;
      fmt::print("  t/T {:.4f} drawn/exact {:.4f} drawn {:.4f} left {:.4f} (layers) charged {:.3f} standing {} of {} ymin/dx {:.2f}\n",
                 time / r.analytic, drawn / exact, drawn / layer, left / layer, charged / layer,
                 sim.absorption_policy().statistics().absorbing, sim.particles().size(), ymin / static_cast<double>(dx));
    }
    t_prev = time;
    left_prev = left;
    drawn_prev = drawn;
  }
  return r;
}

}  // namespace

TEST_CASE("puddle soak time follows Washburn's law and scales as N^2", "[absorption][long]") {
  // Soak-in time of a standing puddle of depth H (volume per area; absorbable share f = 1) on a sheet of
  // porosity phi whose front follows l^2 = l0^2 + k t: the paper has drawn the share q of the puddle when
  // phi l = q H, at t_q = ((q H / phi)^2 - l0^2) / k. Asserted: t_50 and t_90 of the volume the paper drew
  // in, within 5% of the analytic value, for 1, 4, 16 layers (so the soak time scales as N^2).
  const real dx = real(1e-3);
  for (const int layers : {1, 4, 16}) {
    const puddle_run r = soak_puddle(layers, 8, dx);
    const double a50 = washburn_time(0.5, r.depth, r.phi, r.l0, r.k), a90 = washburn_time(0.9, r.depth, r.phi, r.l0, r.k);
    const double e50 = r.drawn50 / a50 - 1, e90 = r.drawn90 / a90 - 1;
    fmt::print(
        "puddle {:2} layers ({} particles, depth {:.3f} mm, T = {:.4f} s): drawn 50% at {:.4f} s (analytic {:.4f}, {:+.3f}), 90% at {:.4f} "
        "s "
        "(analytic {:.4f}, {:+.3f}); left the fluid 50% at {:.4f} s ({:+.3f}), 90% at {:.4f} s ({:+.3f}), last particle at {:.4f} s "
        "({:+.3f} T); largest drawn-but-standing {:.2f} layers\n",
        layers, r.particles, r.depth * 1e3, r.analytic, r.drawn50, a50, e50, r.drawn90, a90, e90, r.left50, r.left50 / a50 - 1, r.left90,
        r.left90 / a90 - 1, r.last, r.last / r.analytic - 1, r.max_lag);
    CHECK(std::abs(e50) < 0.05);
    CHECK(std::abs(e90) < 0.05);
    // The particles leave whole, a layer at a time per place: the last one goes when the front has drawn the
    // whole depth, and what the paper drew but the fluid still holds is at most about one layer.
    CHECK(std::abs(r.last / r.analytic - 1) < 0.05);
    CHECK(r.max_lag < 1.5);
  }
}

TEST_CASE("puddle soak time with the paper stepping once per interval", "[absorption]") {
  // The 4-layer puddle of the case above (T = 0.16 s, frames of T / 400, sub-steps of at most 1 ms) with the paper
  // stepping every T / 40 (absorption settings.interval). The fronts are exact for any step, but between two paper
  // steps the sheet shows the state of the last one: the soak-in times are those of the case above (within 5% of
  // Washburn's) plus at most one interval, never earlier.
  const real dx = real(1e-3);
  const puddle_run every = soak_puddle(4, 8, dx);
  ps::absorption::lucas_washburn::settings_type a;
  a.interval = static_cast<real>(every.analytic / 40);
  const puddle_run r = soak_puddle(4, 8, dx, a);
  const double a50 = washburn_time(0.5, r.depth, r.phi, r.l0, r.k), a90 = washburn_time(0.9, r.depth, r.phi, r.l0, r.k);
  const double e50 = r.drawn50 / a50 - 1, e90 = r.drawn90 / a90 - 1;
  fmt::print(
      "puddle 4 layers, paper interval {:.2f} ms (T = {:.4f} s): drawn 50% {:+.3f} (every sub-step {:+.3f}), 90% {:+.3f} ({:+.3f}); last "
      "particle {:+.3f} T ({:+.3f} T); in intervals: 50% {:+.2f}, 90% {:+.2f}\n",
      1e3 * static_cast<double>(a.interval), r.analytic, e50, every.drawn50 / a50 - 1, e90, every.drawn90 / a90 - 1,
      r.last / r.analytic - 1, every.last / every.analytic - 1, (r.drawn50 - a50) / static_cast<double>(a.interval),
      (r.drawn90 - a90) / static_cast<double>(a.interval));
  const double iv = static_cast<double>(a.interval);
  CHECK(e50 > -0.05);
  CHECK(r.drawn50 - a50 < 0.05 * a50 + iv);
  CHECK(e90 > -0.05);
  CHECK(r.drawn90 - a90 < 0.05 * a90 + iv);
  CHECK(std::abs(r.last - r.analytic) < 0.05 * r.analytic + iv);
}

TEST_CASE("puddle: the particles leave the fluid at most a layer behind the paper's front; the lag shrinks with the spacing",
          "[absorption]") {
  // A 4 mm deep puddle at 1 mm and 0.5 mm spacing (4 and 8 layers). The liquid leaves the fluid as whole
  // particles, so the volume that has left lags what the paper drew by up to one particle per place: in depth,
  // one spacing, which shrinks with the spacing. (The times at which 50% or 90% has left the fluid follow a
  // staircase of layers and are printed; the last particle is printed too: at 0.5 mm a partial top layer
  // must fall one spacing, sqrt(2 s / g) = 10 ms, once the layer under it has gone.)
  double lag_depth[2] = {0, 0}, err90[2] = {0, 0};
  int q = 0;
  for (const real dx : {real(1e-3), real(5e-4)}) {
    const int layers = static_cast<int>(std::lround(4e-3 / static_cast<double>(dx)));
    const puddle_run r = soak_puddle(layers, 8, dx);
    const double a90 = washburn_time(0.9, r.depth, r.phi, r.l0, r.k);
    lag_depth[q] = r.max_lag * r.depth / layers;
    err90[q] = r.left90 / a90 - 1;
    fmt::print(
        "puddle 4 mm deep at spacing {:.1f} mm ({} layers): largest drawn-but-standing {:.2f} layers = {:.3f} mm; 90% left the fluid at "
        "{:.4f} s (analytic t_90 {:.4f} s, {:+.3f}); drawn 90% at {:.4f} s ({:+.3f}); last particle {:+.3f} T\n",
        static_cast<double>(dx) * 1e3, layers, r.max_lag, lag_depth[q] * 1e3, r.left90, a90, err90[q], r.drawn90, r.drawn90 / a90 - 1,
        r.last / r.analytic - 1);
    ++q;
  }
  // The lag is one layer of particles at either spacing, so in depth it halves with the spacing.
  CHECK(lag_depth[1] < 0.6 * lag_depth[0]);
  CHECK(lag_depth[0] < 1.5e-3);
}

namespace {

struct drop_run {
  double contact = -1;                        // first sub-step frame in which the paper drew liquid, s
  double drawn50 = 0, drawn90 = 0, last = 0;  // since contact: paper drew 50% / 90% of the drop; the last particle left, s
  double area50 = 0;                          // area under standing liquid when the paper had drawn 50%, m^2
  std::size_t particles = 0;
};

// A drop of radius 3 mm set just above a thick sheet at spacing dx (capillary pressure only, no wicking).
drop_run drop_soak(real dx) {
  ps::paper_material paper = drop_scene::absorbent_paper();
  ps::absorption::lucas_washburn::settings_type a;
  a.hydrostatic = ps::absorption::hydrostatic_model::none;
  a.wicking = 0;
  const real radius = real(0.003);
  auto sim = drop_scene::build(paper, drop_scene::watercolor(), radius, radius + dx, a, dx, real(0.012));
  drop_run r;
  r.particles = sim.particles().size();
  const double v0 = drop_scene::fluid_volume(sim);
  double t_prev = 0, drawn_prev = 0;
  const auto crossing = [&](double share, double now, double time, double& out) {
    const double target = share * v0;
    if (out == 0 && now >= target) out = now > drawn_prev ? t_prev + (time - t_prev) * (target - drawn_prev) / (now - drawn_prev) : time;
  };
  while (sim.time() < real(1) && r.last == 0) {
    const ps::step_report rep = sim.advance(real(2.5e-4));
    REQUIRE_FALSE(rep.non_finite_state);
    const double t = static_cast<double>(sim.time());
    const auto& sh = sim.absorption_policy().sheet();
    double drawn = 0;
    for (std::size_t c = 0; c < sh.map().cell_count(); ++c) drawn += sh.taken(c);
    drawn *= static_cast<double>(sh.map().cell_area());
    if (r.drawn50 == 0 && drawn >= 0.5 * v0)
      r.area50 = static_cast<double>(sim.absorption_policy().statistics().covered_cells) * static_cast<double>(sh.map().cell_area());
    crossing(0.5, drawn, t, r.drawn50);
    crossing(0.9, drawn, t, r.drawn90);
    if (r.contact < 0 && drawn > 0) r.contact = t_prev;
    if (sim.particles().size() == 0) r.last = t;
    t_prev = t;
    drawn_prev = drawn;
  }
  r.drawn50 -= r.contact;
  r.drawn90 -= r.contact;
  r.last -= r.contact;
  return r;
}

}  // namespace

// Hidden (about a minute): docs/validation.md "Washburn per place on the paper" records its figures.
TEST_CASE("drop soak time under refinement", "[absorption][.]") {
  std::vector<drop_run> runs;
  for (const real dx : {real(1e-3), real(7e-4), real(5e-4), real(3.5e-4)}) {
    runs.push_back(drop_soak(dx));
    const drop_run& r = runs.back();
    fmt::print(
        "drop of radius 3 mm at spacing {:.2f} mm ({} particles), first contact at {:.4f} s; since then: paper drew 50% at {:.4f} s "
        "(covered area then {:.1f} mm^2), 90% at {:.4f} "
        "s, last particle left at {:.4f} s\n",
        static_cast<double>(dx) * 1e3, r.particles, r.contact, r.drawn50, r.area50 * 1e6, r.drawn90, r.last);
  }
  for (const auto pick : {&drop_run::drawn50, &drop_run::drawn90, &drop_run::last}) {
    double lo = 1e9, hi = 0;
    for (const drop_run& r : runs) {
      lo = std::min(lo, r.*pick);
      hi = std::max(hi, r.*pick);
    }
    fmt::print("  successive differences {:.4f} s, {:.4f} s, {:.4f} s; spread {:.1f}%\n", std::abs(runs[1].*pick - runs[0].*pick),
               std::abs(runs[2].*pick - runs[1].*pick), std::abs(runs[3].*pick - runs[2].*pick), 100 * (hi / lo - 1));
    // Measured (docs/validation.md): 10% for t_50, 15% for t_90, 37% for the last particle. The successive
    // differences do not shrink: the drop's spreading (SPH without surface tension) differs with the
    // resolution (covered area 88 mm^2 at 1 mm, 67 mm^2 at 0.35 mm when half had soaked in), and the soak
    // time of a footprint goes as (V / A)^2. Asserted: the two volume measures within 20% of each other.
    if (pick != &drop_run::last) CHECK(hi < 1.2 * lo);
  }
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
