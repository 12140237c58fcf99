#pragma once
// The Gaussian diffusion case on a diffusion_cloud: pigment 0 starts as c = exp(-|x|^2 / (2 sigma0^2)) (peak 1)
// about the origin and, with a constant diffusivity D in an unbounded medium, stays a Gaussian of variance
// sigma0^2 + 2 D t per axis. Its set-up, exact solution and measurement (the mass-weighted variance) are shared
// by tests/validation/diffusion_test.cpp ("Gaussian spreading") and the diffusion benchmarks
// (bench/common/gaussian_diffusion.hpp: bench/sweeps/diffusion_sweep.cpp, resolution_sweep.cpp), so the case
// the validation asserts on is the case the sweeps measure. Each caller keeps its own cloud size, material
// and jitter seed.

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "cases/diffusion_fixture.hpp"

namespace paintsph_test {

/// A Gaussian of pigment 0 about the origin spreading with constant diffusivity.
struct gaussian_case {
  double sigma0 = 0.03;       ///< initial standard deviation per axis, m
  double diffusivity = 1e-4;  ///< D, m^2/s

  /// Time at which the variance has doubled, sigma0^2 / (2 D), s.
  [[nodiscard]] constexpr double doubling_time() const { return sigma0 * sigma0 / (2 * diffusivity); }

  /// Exact variance per axis at time t (s), sigma0^2 + 2 D t, m^2.
  [[nodiscard]] constexpr double variance_at(double t) const { return sigma0 * sigma0 + 2 * diffusivity * t; }

  /// Exact concentration at x (m) at time t (s): (sigma0^2 / sigma^2)^(3/2) exp(-|x|^2 / (2 sigma^2)), sigma^2 = variance_at(t).
  [[nodiscard]] double concentration_at(const ps::vec3& x, double t) const {
    const double s2 = variance_at(t);
    return std::pow(sigma0 * sigma0 / s2, 1.5) * std::exp(-static_cast<double>(x.squaredNorm()) / (2 * s2));
  }

  /// Fills `cl` (its materials already added) with n^3 lattice sites of material 0 centred on the origin, each
  /// jittered by up to +-jitter spacings (random seed `seed`), computes its lists and densities and sets pigment 0
  /// to the initial Gaussian.
  void fill(diffusion_cloud& cl, int n, real jitter, std::uint32_t seed) const {
    cl.fill(n, n, n, jitter, seed, [](const ps::vec3&) { return std::uint16_t{0}; });
    cl.refresh();
    for (std::size_t i = 0; i < cl.fluid.size(); ++i)
      cl.fluid.concentration(i)[0] =
          static_cast<real>(std::exp(-static_cast<double>(cl.fluid.positions()[i].squaredNorm()) / (2 * sigma0 * sigma0)));
  }
};

/// Mass-weighted variance per axis of pigment 0 about the origin, sum m c |x|^2 / (3 sum m c), m^2 (in double).
inline double mass_weighted_variance(const diffusion_cloud& cl) {
  double w = 0, v = 0;
  for (std::size_t i = 0; i < cl.fluid.size(); ++i) {
    const double mc = static_cast<double>(cl.fluid.masses()[i]) * static_cast<double>(cl.fluid.concentration(i)[0]);
    w += mc;
    v += mc * static_cast<double>(cl.fluid.positions()[i].squaredNorm());
  }
  return v / w / 3;
}

/// Advances the cloud by t seconds in `calls` apply() calls of t / calls each (the policy sub-cycles inside).
template <class Policy>
void diffuse(Policy& p, diffusion_cloud& cl, double t, int calls) {
  for (int k = 0; k < calls; ++k) {
    auto ctx = cl.context(static_cast<real>(t / calls));
    p.apply(ctx);
  }
}

}  // namespace paintsph_test
