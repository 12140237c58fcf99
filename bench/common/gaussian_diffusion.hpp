#pragma once
// The Gaussian diffusion case of bench/sweeps/diffusion_sweep.cpp and resolution_sweep.cpp: a Gaussian of
// pigment (sigma0 = 3 cm, D = 1e-4 m^2/s) in a 0.36 m cube of static particles, spread until its variance
// doubles (t = 4.5 s, 10 flow steps), and its two measurements: the relative L2 error of c at the particles
// and the error of the mass-weighted variance against sigma0^2 + 2 D t.
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "../../tests/diffusion/diffusion_fixture.hpp"
#include "paintsph/core/materials.hpp"

namespace paintsph_bench::gaussian {

namespace ps = paintsph;
using paintsph_test::diffusion_cloud;

inline constexpr double box = 0.36;                              ///< cube side, m
inline constexpr double sigma0 = 0.03;                           ///< initial standard deviation per axis, m
inline constexpr double d_fick = 1e-4;                           ///< diffusivity, m^2/s
inline constexpr double t_end = sigma0 * sigma0 / (2 * d_fick);  ///< the variance doubles, s
inline constexpr int steps = 10;                                 ///< flow steps of t_end / steps (sub-cycled inside)

/// Exact concentration at x at t_end (peak 1 at t = 0).
inline double exact(const ps::vec3& x) {
  const double s2 = sigma0 * sigma0 + 2 * d_fick * t_end;
  return std::pow(sigma0 * sigma0 / s2, 1.5) * std::exp(-static_cast<double>(x.squaredNorm()) / (2 * s2));
}

/// Variance per axis of sigma0^2 + 2 D t_end, the exact value at t_end, m^2.
inline constexpr double exact_variance = sigma0 * sigma0 + 2 * d_fick * t_end;

/// The cloud at the given spacing (m), lattice or jittered by +-jitter spacings, with the initial Gaussian.
inline std::unique_ptr<diffusion_cloud> make_cloud(double spacing, ps::real jitter) {
  auto cl = std::make_unique<diffusion_cloud>(static_cast<ps::real>(spacing), 1);
  ps::fluid_material m;
  m.diffusivity = static_cast<ps::real>(d_fick);
  m.diffusivity_weight = ps::real(2e-6);  // m^3/s
  cl->add_material(m);
  const int n = static_cast<int>(std::lround(box / spacing));
  cl->fill(n, n, n, jitter, 17, [](const ps::vec3&) { return std::uint16_t{0}; });
  cl->refresh();
  for (std::size_t i = 0; i < cl->fluid.size(); ++i)
    cl->fluid.concentration(i)[0] =
        static_cast<ps::real>(std::exp(-static_cast<double>(cl->fluid.positions()[i].squaredNorm()) / (2 * sigma0 * sigma0)));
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
  for (int k = 0; k < steps; ++k) {
    auto ctx = cl.context(static_cast<ps::real>(t_end / steps));
    p.apply(ctx);
  }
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

/// Mass-weighted variance per axis of pigment 0 about the origin, m^2 (as tests/validation/diffusion_test.cpp).
inline double variance(const diffusion_cloud& cl) {
  double w = 0, v = 0;
  for (std::size_t i = 0; i < cl.fluid.size(); ++i) {
    const double mc = static_cast<double>(cl.fluid.masses()[i]) * static_cast<double>(cl.fluid.concentration(i)[0]);
    w += mc;
    v += mc * static_cast<double>(cl.fluid.positions()[i].squaredNorm());
  }
  return v / w / 3;
}

}  // namespace paintsph_bench::gaussian
