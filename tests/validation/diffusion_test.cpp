// Known-answer validation of pigment diffusion (reference/validation.md, "Pigment diffusion").
//
// The policies run directly on a static particle cloud (diffusion_fixture.hpp builds the same neighbour
// lists, densities and step_context that basic_simulation hands them every sub-step), so what is tested
// is the code the simulation calls, without fluid motion.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <fmt/format.h>

#include "cases/diffusion_fixture.hpp"
#include "cases/gaussian_case.hpp"
#include "paintsph/diffusion/curvature_fick.hpp"
#include "paintsph/diffusion/fick.hpp"

using paintsph_test::diffuse;
using paintsph_test::diffusion_cloud;
namespace ps = paintsph;
using ps::real;

namespace {

constexpr real s = real(0.01);  // spacing, m
constexpr std::uint16_t first = 0;

std::uint16_t only_first(const ps::vec3&) { return first; }

// Gaussian of variance sigma0^2 per axis (sigma0 = 3 s), D = 1e-4 m^2/s, run until sigma^2 doubles; returns the relative
// error of sigma^2 (gaussian_case.hpp: the set-up and measurement diffusion_sweep and resolution_sweep share).
double gaussian_error(real jitter, double& increment_error) {
  diffusion_cloud cl(s, 1);
  ps::fluid_material m;
  m.diffusivity = real(1e-4);
  cl.add_material(m);
  const paintsph_test::gaussian_case g{3 * static_cast<double>(s), 1e-4};
  g.fill(cl, 40, jitter, 7);
  const double t = g.doubling_time();
  const double v0 = paintsph_test::mass_weighted_variance(cl);
  ps::diffusion::fick f;
  diffuse(f, cl, t, 10);
  const double v1 = paintsph_test::mass_weighted_variance(cl), expect = g.variance_at(t);
  increment_error = (v1 - v0) / (2 * g.diffusivity * t) - 1;
  fmt::print(
      "Gaussian spreading (fick, 40^3, jitter {:.2f} s): sigma0^2 sampled {:.4g} m^2 (exact {:.4g}), sigma^2(t) {:.5g} m^2, "
      "expected sigma0^2 + 2Dt = {:.5g}: error {:+.3f}% (of the increment 2Dt: {:+.3f}%), {} sub-cycles\n",
      static_cast<double>(jitter), v0, g.sigma0 * g.sigma0, v1, expect, 100 * (v1 / expect - 1), 100 * increment_error,
      f.total_subcycles());
  return v1 / expect - 1;
}

// Front radius of the c = 0.5 iso-contour against angle in the plane z = 0 of a slab (Shepard interpolation,
// averaged over three planes), at B angles; returns the radii, m.
std::vector<double> front_radii(const diffusion_cloud& cl, int bins) {
  const auto x = cl.fluid.positions();
  auto field = [&](const ps::vec3& p) {
    double num = 0, den = 0;
    cl.fluid_search.for_each_near(p, cl.kernel.support(), [&](std::uint32_t j) {
      const double w = static_cast<double>(cl.fluid.masses()[j] / cl.fluid.densities()[j] * cl.kernel.value((p - x[j]).norm()));
      num += w * static_cast<double>(cl.fluid.concentration(j)[0]);
      den += w;
    });
    return den > 0 ? num / den : 0.0;
  };
  const double ds = 0.1 * static_cast<double>(s), r_max = 25 * static_cast<double>(s),
               r_min = 5 * static_cast<double>(s);  // c > 0.5 inside r_min
  std::vector<double> r(static_cast<std::size_t>(bins), 0.0);
  for (int b = 0; b < bins; ++b) {
    const double th = 2 * std::numbers::pi * (b + 0.5) / bins;
    for (int layer = -1; layer <= 1; ++layer) {
      const real z = static_cast<real>(layer * 1.5 * static_cast<double>(s));
      double prev = 1, pr = r_min - ds, found = r_max;
      for (double rr = r_min; rr < r_max; rr += ds) {
        const double c = field(ps::vec3(static_cast<real>(rr * std::cos(th)), static_cast<real>(rr * std::sin(th)), z));
        if (c < 0.5) {
          found = pr + (rr - pr) * (prev - 0.5) / (prev - c);
          break;
        }
        prev = c;
        pr = rr;
      }
      r[static_cast<std::size_t>(b)] += found / 3;
    }
  }
  return r;
}

struct roughness {
  double mean = 0, sd = 0;  // m
};
roughness measure(const std::vector<double>& r) {
  roughness q;
  for (double v : r) q.mean += v;
  q.mean /= static_cast<double>(r.size());
  for (double v : r) q.sd += (v - q.mean) * (v - q.mean);
  q.sd = std::sqrt(q.sd / static_cast<double>(r.size()));
  return q;
}

}  // namespace

TEST_CASE("Gaussian spreading on a lattice (fick)", "[validation][diffusion]") {
  double inc = 0;
  const double e = gaussian_error(0, inc);
  CHECK(std::abs(e) < 0.03);
  CHECK(std::abs(inc) < 0.03);
}

TEST_CASE("Gaussian spreading on jittered particles (fick)", "[validation][diffusion]") {
  double inc = 0;
  const double e = gaussian_error(real(0.25), inc);
  CHECK(std::abs(e) < 0.05);
  CHECK(std::abs(inc) < 0.05);
}

TEST_CASE("step profile erfc (fick)", "[validation][diffusion]") {
  // c = c0 for x < 0, 0 beyond, in an 80 x 16 x 16 bar; compare with (c0/2) erfc(x / (2 sqrt(D t))) in the core.
  diffusion_cloud cl(s, 1);
  ps::fluid_material m;
  m.diffusivity = real(1e-4);
  cl.add_material(m);
  cl.fill(80, 16, 16, 0, 1, only_first);
  cl.refresh();
  const double c0 = 0.8, d = 1e-4, t = 4 * static_cast<double>(s * s) / d;  // 2 sqrt(Dt) = 4 s
  for (std::size_t i = 0; i < cl.fluid.size(); ++i)
    cl.fluid.concentration(i)[0] = cl.fluid.positions()[i].x() < 0 ? static_cast<real>(c0) : real(0);
  ps::diffusion::fick f;
  diffuse(f, cl, t, 10);
  double max_err = 0, sum2 = 0, max_err_all = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < cl.fluid.size(); ++i) {
    const auto& p = cl.fluid.positions()[i];
    const double exact = c0 / 2 * std::erfc(static_cast<double>(p.x()) / (2 * std::sqrt(d * t)));
    const double e = std::abs(static_cast<double>(cl.fluid.concentration(i)[0]) - exact) / c0;
    max_err_all = std::max(max_err_all, e);
    if (std::abs(p.y()) < 4 * s && std::abs(p.z()) < 4 * s) {
      max_err = std::max(max_err, e);
      sum2 += e * e;
      ++n;
    }
  }
  const double rms = std::sqrt(sum2 / static_cast<double>(n));
  fmt::print(
      "step profile erfc (fick, 80x16x16 lattice, 2 sqrt(Dt) = 4 s): core max error {:.3f}% of c0, core RMS {:.3f}%, "
      "max over all particles (free surfaces included) {:.3f}%\n",
      100 * max_err, 100 * rms, 100 * max_err_all);
  CHECK(max_err < 0.02);
  CHECK(rms < 0.005);
}

namespace {
// Conservation and bounds over 1000 steps: 16^3 jittered particles of two materials (D ratio 4), K = 2
// pigments (a random field and a step). Returns false if any check failed (and prints the figures).
template <class Policy>
void check_conservation(Policy& p, const char* name, int steps) {
  diffusion_cloud cl(s, 2);
  ps::fluid_material binder, solvent;
  binder.diffusivity = real(2.5e-5);
  solvent.diffusivity = real(1e-4);
  binder.diffusivity_weight = real(1e-6);
  solvent.diffusivity_weight = real(4e-6);
  cl.add_material(binder);
  cl.add_material(solvent);
  cl.fill(16, 16, 16, real(0.25), 3, [](const ps::vec3& x) { return static_cast<std::uint16_t>(x.y() > 0 ? 1 : 0); });
  cl.refresh();
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (std::size_t i = 0; i < cl.fluid.size(); ++i) {
    cl.fluid.concentration(i)[0] = static_cast<real>(u(rng));
    cl.fluid.concentration(i)[1] = cl.fluid.positions()[i].x() < 0 ? real(1) : real(0);
  }
  const double t0 = cl.total(0), t1 = cl.total(1);
  auto range = [&](std::size_t q) {
    real lo = 1, hi = 0;
    for (std::size_t i = 0; i < cl.fluid.size(); ++i) {
      lo = std::min(lo, cl.fluid.concentration(i)[q]);
      hi = std::max(hi, cl.fluid.concentration(i)[q]);
    }
    return std::pair{lo, hi};
  };
  const auto [lo0, hi0] = range(0);
  const real dt = real(0.05);  // s: one sub-cycle per step (the explicit limit here is about 0.067 s)
  real lo = 1, hi = 0;
  for (int k = 0; k < steps; ++k) {
    auto ctx = cl.context(dt);
    p.apply(ctx);
    for (std::size_t q = 0; q < 2; ++q) {
      const auto [l, u2] = range(q);
      lo = std::min(lo, l);
      hi = std::max(hi, u2);
    }
  }
  const auto [lo_end, hi_end] = range(0);
  const double drift0 = cl.total(0) / t0 - 1, drift1 = cl.total(1) / t1 - 1;
  fmt::print(
      "conservation ({}, 16^3 jittered, 2 materials, K = 2, {} steps, {} sub-cycles): relative drift of sum m c {:.2e} (random field), "
      "{:.2e} (step); over all steps c in [{:.3g}, {:.7f}]; random field range [{:.4f}, {:.4f}] -> [{:.4f}, {:.4f}]\n",
      name, steps, p.total_subcycles(), drift0, drift1, static_cast<double>(lo), static_cast<double>(hi), static_cast<double>(lo0),
      static_cast<double>(hi0), static_cast<double>(lo_end), static_cast<double>(hi_end));
  CHECK(std::abs(drift0) < 1e-5);
  CHECK(std::abs(drift1) < 1e-5);
  CHECK(lo >= real(-1e-6));
  CHECK(hi <= real(1) + real(1e-6));
  CHECK(lo_end >= lo0 - real(1e-6));  // no new extrema
  CHECK(hi_end <= hi0 + real(1e-6));
}
}  // namespace

TEST_CASE("pigment conservation and bounds (fick)", "[validation][diffusion]") {
  ps::diffusion::fick f;
  check_conservation(f, "fick", 1000);
}

TEST_CASE("pigment conservation and bounds (curvature_fick)", "[validation][diffusion]") {
  ps::diffusion::curvature_fick f;
  f.settings.max_diffusivity = real(1e-4);
  check_conservation(f, "curvature_fick", 1000);
}

TEST_CASE("binder and solvent: asymmetric spreading across an interface (fick)", "[validation][diffusion]") {
  // Binder (D1) for x < 0, solvent (D2 = 4 D1) for x > 0. The exact solution from a point source on the
  // interface (continuous c, continuous flux) is c = A(t) exp(-x^2 / (4 D_side t)) on each side: the pigment
  // splits sqrt(D2) : sqrt(D1) between the sides and each side's one-sided variance grows as 2 D_side t.
  // Start from it at t0, run to 2 t0.
  diffusion_cloud cl(s, 1);
  ps::fluid_material binder, solvent;
  binder.diffusivity = real(2.5e-5);
  solvent.diffusivity = real(1e-4);
  cl.add_material(binder);
  cl.add_material(solvent);
  cl.fill(72, 12, 12, 0, 1, [](const ps::vec3& x) { return static_cast<std::uint16_t>(x.x() > 0 ? 1 : 0); });
  cl.refresh();
  const double d1 = 2.5e-5, d2 = 1e-4, t0 = 8.0;
  for (std::size_t i = 0; i < cl.fluid.size(); ++i) {
    const double x = static_cast<double>(cl.fluid.positions()[i].x());
    cl.fluid.concentration(i)[0] = static_cast<real>(0.5 * std::exp(-x * x / (4 * (x > 0 ? d2 : d1) * t0)));
  }
  struct sides {
    double mass[2] = {0, 0}, var[2] = {0, 0};
  };
  auto measure_sides = [&] {
    sides r;
    for (std::size_t i = 0; i < cl.fluid.size(); ++i) {
      const auto& p = cl.fluid.positions()[i];
      if (std::abs(p.y()) > 3 * s || std::abs(p.z()) > 3 * s) continue;  // core: away from the free side surfaces
      const double x = static_cast<double>(p.x());
      const double mc = static_cast<double>(cl.fluid.masses()[i]) * static_cast<double>(cl.fluid.concentration(i)[0]);
      const int k = x > 0 ? 1 : 0;
      r.mass[k] += mc;
      r.var[k] += mc * x * x;
    }
    for (int k = 0; k < 2; ++k) r.var[k] /= r.mass[k];
    return r;
  };
  const sides a = measure_sides();
  ps::diffusion::fick f;
  diffuse(f, cl, t0, 20);
  const sides b = measure_sides();
  const double ratio = b.mass[1] / b.mass[0], expect_ratio = std::sqrt(d2 / d1);
  const double inc1 = (b.var[0] - a.var[0]) / (2 * d1 * t0), inc2 = (b.var[1] - a.var[1]) / (2 * d2 * t0);
  fmt::print(
      "binder and solvent (fick, D2/D1 = 4, 72x12x12 lattice): pigment solvent/binder {:.4f} (exact sqrt(D2/D1) = {:.4f}, at start "
      "{:.4f}); "
      "one-sided variance growth / 2 D t: binder {:.4f}, solvent {:.4f} (exact 1); spread sigma solvent/binder {:.3f} (exact 2)\n",
      ratio, expect_ratio, a.mass[1] / a.mass[0], inc1, inc2, std::sqrt(b.var[1] / b.var[0]));
  CHECK(ratio == Approx(expect_ratio).epsilon(0.03));
  CHECK(inc1 == Approx(1).epsilon(0.05));
  CHECK(inc2 == Approx(1).epsilon(0.05));
  CHECK(b.var[1] > 3 * b.var[0]);
}

TEST_CASE("curvature-based diffusivity makes irregular fronts (curvature_fick vs fick)", "[validation][diffusion]") {
  // A disc of pigment (radius 10 s) through a jittered slab (56 x 56 x 8, jitter 0.25 s). Front roughness =
  // standard deviation over 72 angles of the radius of the c = 0.5 iso-contour, relative to its mean.
  auto run = [](auto& policy, double t) {
    diffusion_cloud cl(s, 1);
    ps::fluid_material m;
    m.diffusivity = real(1e-4);
    m.diffusivity_weight = real(1e-4);  // m^3/s, so that D = omega kappa is in m^2/s
    cl.add_material(m);
    cl.fill(56, 56, 8, real(0.25), 11, only_first);
    cl.refresh();
    for (std::size_t i = 0; i < cl.fluid.size(); ++i) {
      const auto& p = cl.fluid.positions()[i];
      cl.fluid.concentration(i)[0] = std::hypot(p.x(), p.y()) < 10 * s ? real(1) : real(0);
    }
    const roughness r0 = measure(front_radii(cl, 72));
    diffuse(policy, cl, t, 10);
    const roughness r1 = measure(front_radii(cl, 72));
    return std::pair{r0, r1};
  };
  const double t = 1.6;
  ps::diffusion::fick f;
  ps::diffusion::curvature_fick c;
  c.settings.max_diffusivity = real(4e-4);
  const auto [f0, f1] = run(f, t);
  const auto [c0, c1] = run(c, t);
  fmt::print(
      "front roughness (sd / mean radius of the c = 0.5 contour over 72 angles), start {:.2f}% (mean radius {:.2f} s); after {} s: "
      "fick (D = 1e-4 m^2/s) {:.2f}% (mean {:.2f} s), curvature_fick (omega_D = 1e-4 m^3/s, D_max = 4e-4 m^2/s) {:.2f}% (mean {:.2f} s); "
      "ratio {:.2f}\n",
      100 * f0.sd / f0.mean, f0.mean / static_cast<double>(s), t, 100 * f1.sd / f1.mean, f1.mean / static_cast<double>(s),
      100 * c1.sd / c1.mean, c1.mean / static_cast<double>(s), (c1.sd / c1.mean) / (f1.sd / f1.mean));
  CHECK(c1.sd / c1.mean > 2 * (f1.sd / f1.mean));  // irregular against smooth
  CHECK(c1.sd / c1.mean > c0.sd / c0.mean);        // irregularities grow rather than decay
  CHECK(f1.sd / f1.mean < f0.sd / f0.mean);        // constant D smooths them
}
