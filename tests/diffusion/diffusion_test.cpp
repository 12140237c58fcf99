// Unit tests of the diffusion policies (include/paintsph/diffusion/) and an end-to-end simulation with
// diffusion::fick. Known-answer validations are in tests/validation/diffusion_test.cpp.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>
#include <tbb/global_control.h>

#include "cases/diffusion_fixture.hpp"
#include "paintsph/builder.hpp"
#include "paintsph/diffusion/curvature_fick.hpp"
#include "paintsph/diffusion/fick.hpp"
#include "paintsph/simulation.hpp"

using paintsph_test::diffusion_cloud;
namespace ps = paintsph;
using ps::real;

namespace {
constexpr real s = real(0.01);

// A 12^3 lattice, material 0 with D = 1e-4 m^2/s, pigment 0 = a step in x, pigment 1 = a ramp in y.
diffusion_cloud small_cloud(std::size_t pigments = 2, real jitter = 0) {
  diffusion_cloud cl(s, pigments);
  ps::fluid_material m;
  m.diffusivity = real(1e-4);
  m.diffusivity_weight = real(1e-5);
  cl.add_material(m);
  cl.fill(12, 12, 12, jitter, 9, [](const ps::vec3&) { return std::uint16_t{0}; });
  cl.refresh();
  for (std::size_t i = 0; i < cl.fluid.size(); ++i) {
    const auto c = cl.fluid.concentration(i);
    const auto& p = cl.fluid.positions()[i];
    for (std::size_t q = 0; q < c.size(); ++q) c[q] = q % 2 == 0 ? (p.x() < 0 ? real(1) : real(0)) : real(0.5) + p.y() / (real(12) * s);
  }
  return cl;
}
}  // namespace

TEST_CASE("diffusion::none compiles away", "[diffusion]") {
  STATIC_REQUIRE_FALSE(ps::diffusion::none::enabled);
  STATIC_REQUIRE(ps::step_policy<ps::diffusion::none>);
  STATIC_REQUIRE(ps::step_policy<ps::diffusion::fick>);
  STATIC_REQUIRE(ps::step_policy<ps::diffusion::curvature_fick>);
  STATIC_REQUIRE(ps::step_policy<ps::diffusion::fick, ps::step_context<ps::kernels::wendland_c2>>);
}

TEST_CASE("diffusion settings validation", "[diffusion]") {
  ps::diffusion::fick::settings_type f;
  CHECK_NOTHROW(f.validate());
  f.dt_factor = 0;
  CHECK_THROWS_AS(f.validate(), ps::config_error);
  f.dt_factor = std::nanf("");
  CHECK_THROWS_AS(f.validate(), ps::config_error);
  ps::diffusion::curvature_fick::settings_type c;
  CHECK_NOTHROW(c.validate());
  c.max_diffusivity = -1;
  CHECK_THROWS_AS(c.validate(), ps::config_error);
  c = {};
  c.gradient_floor = 0;
  CHECK_THROWS_AS(c.validate(), ps::config_error);
  for (const real bad : {real(-1e-3), real(2), std::nanf("")}) {
    f = {};
    f.interval = bad;
    CHECK_THROWS_WITH(f.validate(), Catch::Contains("diffusion.interval"));
    c = {};
    c.interval = bad;
    CHECK_THROWS_WITH(c.validate(), Catch::Contains("diffusion.interval"));
  }

  // The builder runs validate() on the policy settings.
  using sim_t = ps::policies<ps::neighbor::uniform_grid, ps::pressure::pcisph, ps::viscosity::explicit_laplacian, ps::elasticity::none,
                             ps::diffusion::fick>;
  ps::simulation_builder<sim_t> b;
  b.spacing(s).add_fluid(ps::fluid_material{}, ps::shapes::box(ps::vec3::Zero(), ps::vec3::Constant(real(0.05))));
  ps::diffusion::fick::settings_type bad;
  bad.dt_factor = 2;
  b.diffusion(bad);
  CHECK_THROWS_AS(b.build(), ps::config_error);
}

TEST_CASE("diffusion sub-cycles: ceil(dt / limit), same result as shorter flow steps", "[diffusion]") {
  const real h = 2 * s, d = real(1e-4);
  const real limit = real(0.1) * h * h / d;  // dt_factor h^2 / D = 0.4 s
  auto a = small_cloud();
  auto probe = a;
  auto b = a;
  ps::diffusion::fick fa, fb, fp;
  {
    auto ctx = probe.context(real(1e-3));
    fp.apply(ctx);
  }
  const real actual = fp.last_limit();
  // On these particles the monotonicity bound 0.5 / max_i sum_j |b_ij D_ij| binds (about 0.1 s^2 / D).
  fmt::print(
      "diffusion sub-cycle limit on a 12^3 lattice (fick, D = 1e-4 m^2/s, s = 0.01 m): {:.4f} s = {:.4f} s^2/D "
      "(dt_factor h^2 / D = {:.4f} s)\n",
      static_cast<double>(actual), static_cast<double>(actual * d / (s * s)), static_cast<double>(limit));
  CHECK(actual <= limit);
  CHECK(actual > real(0.05) * limit);
  {
    auto ctx = a.context(real(3.5) * actual);
    CHECK(fa.max_dt(ctx) == ps::no_dt_limit);  // sub-cycling (default): no limit on the flow step
    fa.apply(ctx);
  }
  CHECK(fa.last_subcycles() == 4);
  for (int k = 0; k < 4; ++k) {
    auto ctx = b.context(real(3.5) * actual / 4);
    fb.apply(ctx);
    CHECK(fb.last_subcycles() == 1);
  }
  const auto ca = a.fluid.concentrations(), cb = b.fluid.concentrations();
  real diff = 0;
  for (std::size_t i = 0; i < ca.size(); ++i) diff = std::max(diff, std::abs(ca[i] - cb[i]));
  INFO("largest difference " << diff);
  CHECK(diff <= real(1e-6));

  ps::diffusion::fick off;
  off.settings.subcycle = false;
  auto ctx = a.context(real(0.01));
  CHECK(off.max_dt(ctx) == Approx(limit).epsilon(1e-5));
  ps::diffusion::curvature_fick cf;
  CHECK(cf.max_dt(ctx) == ps::no_dt_limit);
  cf.settings.subcycle = false;
  CHECK(cf.max_dt(ctx) == Approx(real(0.1) * h * h / cf.settings.max_diffusivity).epsilon(1e-5));
}

TEST_CASE("diffusion with an interval steps once per interval, as one step over it", "[diffusion][interval]") {
  // Ten calls of 0.05 s with an interval of 0.25 s against two calls of 0.25 s: nothing moves between the due
  // calls, and each due call diffuses over the five sub-steps since the last one (the same sub-cycles).
  const auto compare = [](auto fa, const char* name) {
    auto fb = fa;
    fa.settings.interval = real(0.25);
    auto a = small_cloud(), b = small_cloud();
    std::vector<real> before(a.fluid.concentrations().begin(), a.fluid.concentrations().end());
    for (int call = 1; call <= 10; ++call) {
      auto ctx = a.context(real(0.05));
      fa.apply(ctx);
      const bool due = call % 5 == 0;
      const std::vector<real> now(a.fluid.concentrations().begin(), a.fluid.concentrations().end());
      CHECK((now == before) == !due);
      CHECK(ctx.dt == real(0.05));  // the sub-step is the caller's again
      before = now;
    }
    for (int call = 0; call < 2; ++call) {
      auto ctx = b.context(real(0.25));
      fb.apply(ctx);
    }
    CHECK(fa.total_subcycles() == fb.total_subcycles());
    const auto ca = a.fluid.concentrations(), cb = b.fluid.concentrations();
    real diff = 0;
    for (std::size_t i = 0; i < ca.size(); ++i) diff = std::max(diff, std::abs(ca[i] - cb[i]));
    INFO(name << ": largest difference " << diff);
    CHECK(diff <= real(1e-6));
  };
  compare(ps::diffusion::fick{}, "fick");
  ps::diffusion::curvature_fick cf;
  cf.settings.max_diffusivity = real(1e-4);
  compare(cf, "curvature_fick");
}

TEST_CASE("diffusion with no pigments, zero diffusivity, or zero dt does nothing", "[diffusion]") {
  auto none = small_cloud(0);
  ps::diffusion::fick f;
  ps::diffusion::curvature_fick c;
  auto ctx0 = none.context(real(0.1));
  f.apply(ctx0);
  c.apply(ctx0);
  CHECK(f.last_subcycles() == 0);
  CHECK(f.max_dt(ctx0) == ps::no_dt_limit);

  auto a = small_cloud();
  const std::vector<real> before(a.fluid.concentrations().begin(), a.fluid.concentrations().end());
  auto ctx = a.context(0);
  f.apply(ctx);
  a.materials[0].diffusivity = 0;
  a.materials[0].diffusivity_weight = 0;
  auto ctx2 = a.context(real(0.1));
  f.apply(ctx2);
  c.apply(ctx2);
  CHECK(std::equal(before.begin(), before.end(), a.fluid.concentrations().begin()));
}

TEST_CASE("diffusion does not cross into a material with D = 0", "[diffusion]") {
  diffusion_cloud cl(s, 1);
  ps::fluid_material wet, sealed;
  wet.diffusivity = real(1e-4);
  sealed.diffusivity = 0;
  cl.add_material(wet);
  cl.add_material(sealed);
  cl.fill(16, 8, 8, 0, 1, [](const ps::vec3& x) { return static_cast<std::uint16_t>(x.x() > 0 ? 1 : 0); });
  cl.refresh();
  for (std::size_t i = 0; i < cl.fluid.size(); ++i) cl.fluid.concentration(i)[0] = cl.fluid.positions()[i].x() < -3 * s ? real(1) : real(0);
  ps::diffusion::fick f;
  auto ctx = cl.context(real(2));
  f.apply(ctx);
  real sealed_max = 0, wet_edge = 0;
  for (std::size_t i = 0; i < cl.fluid.size(); ++i) {
    if (cl.fluid.materials()[i] == 1)
      sealed_max = std::max(sealed_max, cl.fluid.concentration(i)[0]);
    else if (cl.fluid.positions()[i].x() > -s)
      wet_edge = std::max(wet_edge, cl.fluid.concentration(i)[0]);
  }
  CHECK(sealed_max == 0);
  CHECK(wet_edge > real(0.05));
}

TEST_CASE("diffusion is bitwise identical for any thread count", "[diffusion][threads]") {
  auto run = [](int threads) {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    auto cl = small_cloud(3, real(0.2));
    ps::diffusion::fick f;
    ps::diffusion::curvature_fick c;
    for (int k = 0; k < 5; ++k) {
      auto ctx = cl.context(real(0.05));
      f.apply(ctx);
      c.apply(ctx);
    }
    return std::vector<real>(cl.fluid.concentrations().begin(), cl.fluid.concentrations().end());
  };
  const auto one = run(1), two = run(2), four = run(4);
  CHECK(one == two);
  CHECK(one == four);
}

TEST_CASE("curvature_fick diffusivity: large at a maximum, zero where the field is flat or concave", "[diffusion]") {
  diffusion_cloud cl(s, 1);
  ps::fluid_material m;
  m.diffusivity_weight = real(1e-5);
  cl.add_material(m);
  cl.fill(16, 16, 16, 0, 1, [](const ps::vec3&) { return std::uint16_t{0}; });
  cl.refresh();
  const double sigma = 3 * static_cast<double>(s);
  for (std::size_t i = 0; i < cl.fluid.size(); ++i)
    cl.fluid.concentration(i)[0] =
        static_cast<real>(std::exp(-static_cast<double>(cl.fluid.positions()[i].squaredNorm()) / (2 * sigma * sigma)));
  ps::diffusion::curvature_fick c;
  auto ctx = cl.context(real(1e-4));
  c.apply(ctx);
  const auto kappa = c.curvature();
  REQUIRE(kappa.size() == cl.fluid.size());
  // Near the centre of a Gaussian -lap c / |grad c| = (3 - r^2/sigma^2) / (r / sigma^2 ...) > 0; far out, where
  // the Gaussian is convex from below (r > sqrt(3) sigma), it is < 0.
  real centre = 0, outside = 0;
  for (std::size_t i = 0; i < cl.fluid.size(); ++i) {
    const double r = static_cast<double>(cl.fluid.positions()[i].norm());
    if (r < static_cast<double>(s)) centre = std::max(centre, kappa[i]);
    if (r > 2.2 * sigma && r < 2.6 * sigma) outside = std::min(outside, kappa[i]);
  }
  INFO("kappa at the centre " << centre << " 1/m, outside " << outside << " 1/m");
  CHECK(centre * m.diffusivity_weight > c.settings.max_diffusivity);  // clamped to D_max there
  CHECK(outside < 0);
  for (const real k : kappa) CHECK(std::isfinite(k));
}

namespace {
// Two touching blocks of fluid in a tank (paint with c = 1 beside clean water), a few frames of a full
// simulation with the given diffusion policy: pigment crosses into the water and is conserved.
template <class Diffusion>
void two_blocks(const char* name, const typename Diffusion::settings_type& settings) {
  using sim_policies =
      ps::policies<ps::neighbor::uniform_grid, ps::pressure::pcisph, ps::viscosity::explicit_laplacian, ps::elasticity::none, Diffusion>;
  ps::fluid_material paint, water;
  paint.name = "paint";
  paint.diffusivity = real(2e-5);
  paint.diffusivity_weight = real(1e-6);
  paint.concentrations = {real(1)};
  water.diffusivity = real(1e-4);
  water.diffusivity_weight = real(4e-6);
  water.concentrations = {real(0)};
  const real sp = real(0.01);
  auto sim = ps::simulation_builder<sim_policies>{}
                 .spacing(sp)
                 .diffusion(settings)
                 .add_wall(ps::shapes::container(ps::vec3(real(-0.1), 0, real(-0.05)), ps::vec3(real(0.1), real(0.2), real(0.05)), 2 * sp))
                 .add_fluid(paint, ps::shapes::box(ps::vec3(real(-0.1), 0, real(-0.05)), ps::vec3(0, real(0.08), real(0.05))))
                 .add_fluid(water, ps::shapes::box(ps::vec3(0, 0, real(-0.05)), ps::vec3(real(0.1), real(0.08), real(0.05))))
                 .build();
  REQUIRE(sim.particles().pigment_count() == 1);
  auto total = [&] {
    double t = 0;
    const auto& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i) t += static_cast<double>(p.masses()[i]) * static_cast<double>(p.concentration(i)[0]);
    return t;
  };
  const double t0 = total();
  std::size_t substeps = 0;
  for (int f = 0; f < 5; ++f) {
    const auto r = sim.advance(real(0.01));
    REQUIRE_FALSE(r.non_finite_state);
    substeps += r.substeps;
  }
  const auto& p = sim.particles();
  real water_max = 0, lo = 1, hi = 0;
  bool finite = true;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const real c = p.concentration(i)[0];
    finite = finite && std::isfinite(c) && ps::all_finite(p.positions()[i]);
    lo = std::min(lo, c);
    hi = std::max(hi, c);
    if (p.materials()[i] == 1) water_max = std::max(water_max, c);
  }
  const double drift = total() / t0 - 1;
  fmt::print(
      "simulation with diffusion::{} ({} particles, {} sub-steps, {} diffusion sub-cycles): pigment drift {:.2e}, "
      "largest concentration in the water block {:.4f}, range [{:.3g}, {:.6f}]\n",
      name, p.size(), substeps, sim.diffusion_policy().total_subcycles(), drift, static_cast<double>(water_max), static_cast<double>(lo),
      static_cast<double>(hi));
  CHECK(finite);
  CHECK(std::abs(drift) < 1e-5);
  CHECK(water_max > real(0.002));  // pigment crossed into the clean block
  CHECK(lo >= real(-1e-6));
  CHECK(hi <= real(1) + real(1e-6));
}
}  // namespace

TEST_CASE("simulation with diffusion::fick: two touching blocks exchange pigment and conserve it", "[diffusion][simulation]") {
  two_blocks<ps::diffusion::fick>("fick", {});
}

TEST_CASE("simulation with diffusion::fick every frame: two touching blocks exchange pigment and conserve it",
          "[diffusion][simulation][interval]") {
  ps::diffusion::fick::settings_type st;
  st.interval = real(0.01);  // one diffusion step per 0.01 s frame
  two_blocks<ps::diffusion::fick>("fick, interval 0.01 s", st);
}

TEST_CASE("simulation with diffusion::curvature_fick: two touching blocks exchange pigment and conserve it", "[diffusion][simulation]") {
  ps::diffusion::curvature_fick::settings_type st;
  st.max_diffusivity = real(1e-4);
  two_blocks<ps::diffusion::curvature_fick>("curvature_fick", st);
}
