#pragma once
// The Gaussian diffusion case of bench/sweeps/diffusion_sweep.cpp and resolution_sweep.cpp: a Gaussian of
// pigment (sigma0 = 3 cm, D = 1e-4 m^2/s) in a 0.36 m cube of static particles, spread until its variance
// doubles (t = 4.5 s, 10 flow steps), and its two measurements: the relative L2 error of c at the particles
// and the error of the mass-weighted variance against sigma0^2 + 2 D t.
//
// The Gaussian itself (initial field, exact solution, mass-weighted variance, the flow-step loop) is
// shared/cases/gaussian_case.hpp, the one tests/validation/diffusion_test.cpp validates; it lives beside
// diffusion_fixture.hpp (the static particle cloud), which the diffusion benchmarks already share with the
// tests. This header adds the benchmark's cube, material, timing and L2 error.
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "cases/gaussian_case.hpp"
#include "paintsph/core/materials.hpp"

namespace paintsph_bench::gaussian {

namespace ps = paintsph;
using paintsph_test::diffusion_cloud;
using paintsph_test::mass_weighted_variance;

/// The benchmark's Gaussian: sigma0 = 3 cm, D = 1e-4 m^2/s.
inline constexpr paintsph_test::gaussian_case bench_case{0.03, 1e-4};

inline constexpr double box = 0.36;                          ///< cube side, m
inline constexpr double sigma0 = bench_case.sigma0;          ///< initial standard deviation per axis, m
inline constexpr double d_fick = bench_case.diffusivity;     ///< diffusivity, m^2/s
inline constexpr double t_end = bench_case.doubling_time();  ///< the variance doubles, s
inline constexpr int steps = 10;                             ///< flow steps of t_end / steps (sub-cycled inside)
/// Exact variance per axis at t_end, sigma0^2 + 2 D t_end, m^2.
inline constexpr double exact_variance = bench_case.variance_at(t_end);

/// Exact concentration at x at t_end (peak 1 at t = 0).
inline double exact(const ps::vec3& x) { return bench_case.concentration_at(x, t_end); }

/// The cloud at the given spacing (m), lattice or jittered by +-jitter spacings, with the initial Gaussian.
inline std::unique_ptr<diffusion_cloud> make_cloud(double spacing, ps::real jitter) {
  auto cl = std::make_unique<diffusion_cloud>(static_cast<ps::real>(spacing), 1);
  ps::fluid_material m;
  m.diffusivity = static_cast<ps::real>(d_fick);
  m.diffusivity_weight = ps::real(2e-6);  // m^3/s
  cl->add_material(m);
  bench_case.fill(*cl, static_cast<int>(std::lround(box / spacing)), jitter, 17);
  return cl;
}

/// Wall time and sub-cycles of one run to t_end.
struct run_result {
  double total_ms = 0;
  std::size_t subcycles = 0;
};

/// Runs the policy on the cloud to t_end in `steps` flow steps.
template <class Policy>
run_result run(Policy& p, diffusion_cloud& cl) {
  const auto t0 = std::chrono::steady_clock::now();
  paintsph_test::diffuse(p, cl, t_end, steps);
  const auto t1 = std::chrono::steady_clock::now();
  return {std::chrono::duration<double, std::milli>(t1 - t0).count(), p.total_subcycles()};
}

/// Relative L2 error sqrt(sum V (c - c_ref)^2 / sum V c_ref^2) of c against reference(x).
template <class Ref>
double l2_error(const diffusion_cloud& cl, Ref&& reference) {
  double e2 = 0, r2 = 0;
  for (std::size_t i = 0; i < cl.fluid.size(); ++i) {
    const double v = static_cast<double>(cl.fluid.masses()[i] / cl.fluid.densities()[i]);
    const double r = reference(cl.fluid.positions()[i]);
    const double d = static_cast<double>(cl.fluid.concentration(i)[0]) - r;
    e2 += v * d * d;
    r2 += v * r * r;
  }
  return std::sqrt(e2 / r2);
}

}  // namespace paintsph_bench::gaussian
