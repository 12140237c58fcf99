#pragma once
// A static particle cloud for running a diffusion policy directly (no fluid motion): the same
// step_context, neighbour lists and density sum that basic_simulation hands the policy every sub-step
// (paintsph/testing/policy_harness.hpp).
// Shared by tests/diffusion, tests/validation/diffusion_test.cpp and the diffusion benchmarks.

#include <cstdint>
#include <random>

#include "paintsph/testing/policy_harness.hpp"

namespace paintsph_test {

namespace ps = paintsph;
using ps::real;

/// Particles on a lattice (optionally jittered), one or more materials, lists and densities as the simulation
/// computes them: the library's testing::policy_harness with a lattice filler.
struct diffusion_cloud : ps::testing::policy_harness<> {
  /// spacing s (m), K pigments, support h = 2 s.
  diffusion_cloud(real s, std::size_t pigments) : policy_harness(s, pigments) {}

  /// Fills nx*ny*nz lattice sites centred on the origin (site (i,j,k) at ((i - (nx-1)/2) s, ...)), each
  /// displaced by a uniform random offset in [-jitter s, jitter s]^3. material_of(p) picks the material.
  template <class MaterialOf>
  void fill(int nx, int ny, int nz, real jitter, std::uint32_t seed, MaterialOf&& material_of) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double s = static_cast<double>(spacing), j = static_cast<double>(jitter);
    for (int k = 0; k < nz; ++k)
      for (int jy = 0; jy < ny; ++jy)
        for (int i = 0; i < nx; ++i) {
          const double px = (i - 0.5 * (nx - 1)) * s + j * s * u(rng);
          const double py = (jy - 0.5 * (ny - 1)) * s + j * s * u(rng);
          const double pz = (k - 0.5 * (nz - 1)) * s + j * s * u(rng);
          const ps::vec3 p(static_cast<real>(px), static_cast<real>(py), static_cast<real>(pz));
          add_fluid(p, material_of(p));
        }
  }

  /// Total pigment q, sum m_i c_i, kg (accumulated in double).
  [[nodiscard]] double total(std::size_t q) const { return pigment_total(q); }
};

}  // namespace paintsph_test
