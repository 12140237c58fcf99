#pragma once
// A step context for testing force policies on fixed particle arrangements, without the simulation's pipeline:
// particles at given positions, densities from the SPH sum, neighbour lists (paintsph/testing/policy_harness.hpp).
#include <random>
#include <vector>

#include <paintsph/paintsph.hpp>
#include <paintsph/testing/policy_harness.hpp>

namespace forces_test {

namespace ps = paintsph;
using ps::real;
using ps::vec3;

/// Lattice block of nx*ny*nz particles of spacing s starting at lo + s/2, optionally jittered.
inline std::vector<vec3> block(int nx, int ny, int nz, real s, real jitter = 0, unsigned seed = 1, vec3 lo = vec3::Zero()) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<real> u(-jitter * s, jitter * s);
  std::vector<vec3> x;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        vec3 p = lo + (vec3(real(i), real(j), real(k)) + vec3::Constant(real(0.5))) * s;
        if (jitter > 0) p += vec3(u(rng), u(rng), u(rng));
        x.push_back(p);
      }
  return x;
}

/// Fluid particles (one material), optional wall particles, lists and densities: the library's
/// testing::policy_harness around a given arrangement.
struct fixture : ps::testing::policy_harness<> {
  fixture(const std::vector<vec3>& x, real s, const ps::fluid_material& mat, const std::vector<vec3>& walls = {}) : policy_harness(s) {
    add_material(mat);
    for (const auto& p : x) add_fluid(p, 0);
    for (const auto& p : walls) add_boundary(p);
    refresh();
  }

  /// Fluid and boundary neighbours of particle i.
  [[nodiscard]] std::size_t neighbor_count(std::size_t i) const { return fluid_neighbors.of(i).size() + boundary_neighbors.of(i).size(); }
};

}  // namespace forces_test
