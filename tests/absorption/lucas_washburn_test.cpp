// absorption::lucas_washburn inside a basic_simulation: a drop falling on paper.
#include <algorithm>
#include <cmath>
#include <numeric>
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

void run(drop_scene::sim_type& sim, real duration, real frame = real(0.01)) {
  for (real t = 0; t < duration - real(1e-6); t += frame) {
    const ps::step_report r = sim.advance(frame);
    REQUIRE_FALSE(r.non_finite_state);
  }
}

double lowest_y(const drop_scene::sim_type& sim) {
  double y = 1e9;
  for (const vec3& x : sim.particles().positions()) y = std::min(y, static_cast<double>(x.y()));
  return y;
}

struct profile {
  double max_height = 0;      // tallest standing layer (residue + liquid), m
  double mean_height = 0;     // over covered cells, m
  double pigment_height = 0;  // pigment-weighted mean height above the surface (pigment on the map at 0), m
  double pigment_cv = 0;      // std/mean of the pigment layer over covered cells
  double pigment_peak = 0;    // max/mean of the pigment layer over covered cells
  double residue_max = 0;     // binder residue only, m
  std::size_t covered = 0;    // cells with pigment above 5% of the peak
};

profile measure(const drop_scene::sim_type& sim) {
  profile p;
  const auto& map = sim.absorption_policy().map();
  const auto h = drop_scene::standing_height(sim);
  const auto a = drop_scene::pigment_layer(sim, 0);
  const double peak = *std::max_element(a.begin(), a.end());
  double sum = 0, sum2 = 0, hsum = 0;
  for (std::size_t c = 0; c < a.size(); ++c) {
    p.max_height = std::max(p.max_height, h[c]);
    p.residue_max = std::max(p.residue_max, static_cast<double>(map.residue()[c]));
    if (!(a[c] > 0.05 * peak)) continue;
    ++p.covered;
    sum += a[c];
    sum2 += a[c] * a[c];
    hsum += h[c];
  }
  if (p.covered > 0) {
    const double n = static_cast<double>(p.covered), mean = sum / n;
    p.pigment_cv = std::sqrt(std::max(0.0, sum2 / n - mean * mean)) / mean;
    p.pigment_peak = peak / mean;
    p.mean_height = hsum / n;
  }
  double lifted = 0, total = map.total_pigment(0);
  const auto& f = sim.particles();
  const double surface = static_cast<double>(map.spec().surface_y);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double mc = static_cast<double>(f.masses()[i]) * static_cast<double>(f.concentration(i)[0]);
    lifted += mc * std::max(0.0, static_cast<double>(f.positions()[i].y()) - surface);
    total += mc;
  }
  p.pigment_height = lifted / total;
  return p;
}

void print(const char* label, const drop_scene::sim_type& sim, const profile& p) {
  fmt::print(
      "  {}: {:4} absorbed, standing layer max {:.3f} mm, mean {:.3f} mm, binder residue max {:.4f} mm, pigment height {:.3f} mm, "
      "pigment std/mean {:.2f}, peak/mean {:.2f}, {} cells\n",
      label, sim.absorption_policy().statistics().absorbed, p.max_height * 1e3, p.mean_height * 1e3, p.residue_max * 1e3,
      p.pigment_height * 1e3, p.pigment_cv, p.pigment_peak, p.covered);
}

}  // namespace

TEST_CASE("drop on paper with capillary radius 0 absorbs nothing", "[absorption]") {
  ps::paper_material sealed = drop_scene::absorbent_paper();
  sealed.capillary_radius = 0;
  auto sim = drop_scene::build(sealed, drop_scene::watercolor());
  const std::size_t n0 = sim.particles().size();
  const double v0 = drop_scene::fluid_volume(sim), p0 = drop_scene::fluid_pigment(sim, 0);
  run(sim, real(0.12));
  fmt::print("sealed sheet: {} particles, lowest particle at y = {:.2f} mm after 0.12 s\n", sim.particles().size(), lowest_y(sim) * 1e3);
  CHECK(lowest_y(sim) < 0.0015);  // the drop has landed on the sheet (surface at y = 0)
  CHECK(sim.particles().size() == n0);
  CHECK(sim.absorption_policy().statistics().absorbed == 0);
  CHECK(sim.absorption_policy().statistics().deposited_pigment == 0);
  for (const real l : sim.particles().penetrations()) CHECK(l == 0);
  CHECK(drop_scene::boundary_wetness(sim) == 0);
  CHECK(sim.absorption_policy().map().total_wetness_volume() == 0);
  CHECK(sim.absorption_policy().map().total_pigment(0) == 0);
  CHECK(drop_scene::fluid_volume(sim) == Approx(v0).epsilon(1e-12));
  CHECK(drop_scene::fluid_pigment(sim, 0) == Approx(p0).epsilon(1e-6));
}

TEST_CASE("absorption conserves pigment and liquid volume", "[absorption]") {
  ps::fluid_material paint = drop_scene::watercolor();
  paint.absorbable_fraction = real(0.7);  // 30% binder residue
  auto sim = drop_scene::build(drop_scene::absorbent_paper(), paint);
  const double pig0[2] = {drop_scene::fluid_pigment(sim, 0), drop_scene::fluid_pigment(sim, 1)};
  const double v0 = drop_scene::fluid_volume(sim);
  const std::size_t n0 = sim.particles().size();
  double worst_pig = 0, worst_vol = 0, worst_bnd = 0, worst_wet = 0;
  for (int frame = 0; frame < 15; ++frame) {
    run(sim, real(0.01));
    const auto& map = sim.absorption_policy().map();
    for (std::size_t k = 0; k < 2; ++k) {
      const double fluid = drop_scene::fluid_pigment(sim, k);
      worst_pig = std::max(worst_pig, std::abs(fluid + map.total_pigment(k) - pig0[k]) / pig0[k]);
      worst_bnd = std::max(worst_bnd, std::abs(fluid + drop_scene::boundary_pigment(sim, k) - pig0[k]) / pig0[k]);
    }
    const double vf = drop_scene::fluid_volume(sim);
    worst_vol = std::max(worst_vol, std::abs(vf + map.total_wetness_volume() + map.total_residue_volume() - v0) / v0);
    worst_wet = std::max(worst_wet, std::abs(drop_scene::boundary_wetness(sim) - map.total_wetness_volume()) / v0);
  }
  const auto& st = sim.absorption_policy().statistics();
  fmt::print(
      "conservation: {} of {} particles absorbed in 0.15 s; pigment (fluid + map) rel. error {:.2e}, (fluid + paper particles) {:.2e}; "
      "volume (fluid + wetness + residue) {:.2e}; paper-particle vs map wetness {:.2e}\n",
      st.absorbed, n0, worst_pig, worst_bnd, worst_vol, worst_wet);
  CHECK(st.absorbed > n0 / 4);  // the test exercises absorption
  CHECK(worst_pig < 1e-5);
  CHECK(worst_bnd < 1e-5);
  CHECK(worst_vol < 1e-5);
  CHECK(worst_wet < 1e-5);
  CHECK(sim.absorption_policy().map().total_residue_volume() ==
        Approx(0.3 / 0.7 * sim.absorption_policy().map().total_wetness_volume()).epsilon(1e-4));
}

// "Flatter" in the paper's sense (§4.3: watercolour on paper is thin and flat, paint on canvas thick): the
// pigment ends in a thin layer on the sheet instead of inside a standing body of paint. Measured by the
// pigment-weighted mean height above the surface and by the standing layer (residue + liquid). The lateral
// uniformity of the pigment (std/mean over the footprint) is printed, not asserted: both drops keep their
// footprint's profile, and the two values (about 0.5 each) swap order with small changes of the flow.
TEST_CASE("drop on absorbent paper leaves flatter pigment and less residue than on canvas", "[absorption]") {
  ps::fluid_material paint = drop_scene::watercolor(real(1e-3));  // viscous enough to stand as a dome on canvas
  paint.absorbable_fraction = real(0.9);                          // a little binder stays as residue
  // The paper's front is per place (Washburn for the whole depth standing there, not per particle): the
  // spread drop, about 3 mm deep, soaks into r_c = 1e-5 m paper in about 0.3 s; r_c = 4e-5 m (k 4x) takes it
  // within the 0.2 s that both drops run.
  ps::paper_material paper = drop_scene::absorbent_paper();
  paper.capillary_radius = real(4e-5);
  auto on_paper = drop_scene::build(paper, paint);
  auto on_canvas = drop_scene::build(drop_scene::canvas(), paint);
  const std::size_t n0 = on_paper.particles().size();
  run(on_paper, real(0.2));
  run(on_canvas, real(0.2));
  const profile p = measure(on_paper), c = measure(on_canvas);
  fmt::print("drop of {} particles after 0.2 s:\n", n0);
  print("paper  (r_c = 4e-5 m)", on_paper, p);
  print("canvas (r_c = 1e-8 m)", on_canvas, c);
  CHECK(p.pigment_height < 0.1 * c.pigment_height);
  CHECK(p.max_height < 0.5 * c.max_height);
  CHECK(p.mean_height < 0.5 * c.mean_height);
  CHECK(p.residue_max > 0);  // the binder residue is there, and it is what stands on the paper
  CHECK(p.max_height == Approx(p.residue_max));
}

TEST_CASE("absorption results are bitwise identical for 1 and 2 threads", "[absorption][threads]") {
  auto once = [](std::size_t threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    ps::fluid_material paint = drop_scene::watercolor();
    paint.absorbable_fraction = real(0.8);
    auto sim = drop_scene::build(drop_scene::absorbent_paper(), paint);
    run(sim, real(0.03));  // part way: some particles absorbed, others still in contact
    const auto& map = sim.absorption_policy().map();
    std::vector<real> state(map.pigment().begin(), map.pigment().end());
    state.insert(state.end(), map.residue().begin(), map.residue().end());
    state.insert(state.end(), map.wetness().begin(), map.wetness().end());
    state.insert(state.end(), sim.boundary().deposited.begin(), sim.boundary().deposited.end());
    state.insert(state.end(), sim.boundary().wetness.begin(), sim.boundary().wetness.end());
    state.insert(state.end(), sim.particles().penetrations().begin(), sim.particles().penetrations().end());
    state.insert(state.end(), sim.particles().concentrations().begin(), sim.particles().concentrations().end());
    return std::pair{state, sim.absorption_policy().statistics().absorbed};
  };
  const auto [a, na] = once(1);
  const auto [b, nb] = once(2);
  fmt::print("determinism: {} particles absorbed in 0.03 s with 1 thread, {} with 2\n", na, nb);
  CHECK(na > 0);
  CHECK(na == nb);
  REQUIRE(a.size() == b.size());
  CHECK(std::equal(a.begin(), a.end(), b.begin()));
}

// Float drift (issue 19, item 5): many small contact deposits. The boundary's deposits and the paper map accumulate
// in double, so over 1e5 sub-steps of a drop standing on slowly absorbing canvas the pigment that left the fluid is
// on the paper to 1e-6 relative in the float build too (a float accumulator drifted by 8e-6 in 4,000 sub-steps).
TEST_CASE("pigment deposited on paper is conserved to 1e-6 over 1e5 sub-steps", "[absorption][drift]") {
  ps::absorption::lucas_washburn::settings_type a;
  a.deposition_rate = real(0.05);  // 1/s: a few per cent of the pigment settles over the run, in tiny steps
  auto sim = drop_scene::build(drop_scene::canvas(), drop_scene::watercolor(), real(0.002), real(0.003), a);
  sim.advance(0.05);  // land on the sheet
  const double p0 = drop_scene::fluid_pigment(sim, 0) + drop_scene::boundary_pigment(sim, 0);
  std::size_t substeps = 0;
  while (substeps < 100000) {
    const ps::step_report r = sim.advance(0.05);
    REQUIRE_FALSE(r.non_finite_state);
    substeps += r.substeps;
  }
  const double fluid = drop_scene::fluid_pigment(sim, 0), paper = drop_scene::boundary_pigment(sim, 0);
  const double on_map = sim.absorption_policy().map().total_pigment(0);
  const auto& map = sim.absorption_policy().map();
  double view = 0;
  for (std::size_t c = 0; c < map.cell_count(); ++c) view += static_cast<double>(map.pigment()[c * map.pigment_count() + 0]);
  view *= static_cast<double>(map.cell_area());
  fmt::print(
      "drift: {} sub-steps ({:.2f} s), {} particles standing; pigment in the fluid {:.6e} kg, on the paper particles {:.6e} kg "
      "(relative error {:.2e}), on the map {:.6e} kg (against the particles {:.2e}), the map's float view {:.2e}\n",
      substeps, sim.time(), sim.particles().size(), fluid, paper, (fluid + paper) / p0 - 1, on_map, on_map / paper - 1, view / on_map - 1);
  REQUIRE(paper > 1e-3 * p0);  // the run deposited a measurable share
  CHECK(std::abs((fluid + paper) / p0 - 1) < 1e-6);
  CHECK(std::abs(on_map / paper - 1) < 1e-6);
  CHECK(std::abs(view / on_map - 1) < 1e-6);
}
