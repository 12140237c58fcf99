#pragma once
// A static particle cloud for running a diffusion policy directly (no fluid motion): the same
// step_context, neighbour lists and density sum that basic_simulation hands the policy every sub-step.
// Shared by tests/diffusion, tests/validation/diffusion_test.cpp and the diffusion benchmarks.

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "paintsph/builder.hpp"
#include "paintsph/core/boundary_set.hpp"
#include "paintsph/core/kernels.hpp"
#include "paintsph/core/materials.hpp"
#include "paintsph/core/particle_set.hpp"
#include "paintsph/neighbor/uniform_grid.hpp"
#include "paintsph/step_context.hpp"

namespace paintsph_test {

namespace ps = paintsph;
using ps::real;

/// Particles on a lattice (optionally jittered), one or more materials, lists and densities as the simulation computes them.
struct diffusion_cloud {
  using context_type = ps::step_context<ps::kernels::cubic_spline>;

  real spacing;
  ps::kernels::cubic_spline kernel;
  ps::particle_set fluid;
  ps::boundary_set boundary;
  std::vector<ps::fluid_material> materials;
  std::vector<ps::paper_material> papers;
  ps::neighbor::uniform_grid grid;
  ps::neighbor::neighbor_lists ff, fb;
  std::vector<ps::vec3> accel;
  std::vector<std::uint8_t> remove;
  ps::step_report report;
  ps::aabb domain;

  /// spacing s (m), K pigments, support h = 2 s.
  diffusion_cloud(real s, std::size_t pigments) : spacing(s), kernel(real(2) * s), fluid(pigments) {}

  /// Adds material m (returns its index).
  std::uint16_t add_material(const ps::fluid_material& m) {
    materials.push_back(m);
    return static_cast<std::uint16_t>(materials.size() - 1);
  }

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
          const std::uint16_t mat = material_of(p);
          const real mass = ps::calibrated_mass(kernel, spacing, materials[mat].rest_density);
          const std::size_t idx = fluid.add(p, mass, mat);
          const auto c = fluid.concentration(idx);
          for (std::size_t q = 0; q < c.size() && q < materials[mat].concentrations.size(); ++q) c[q] = materials[mat].concentrations[q];
        }
  }

  /// Neighbour lists and densities for the current positions (what basic_simulation::refresh() does).
  void refresh() {
    domain = {ps::vec3::Constant(real(1e30)), ps::vec3::Constant(real(-1e30))};
    for (const auto& p : fluid.positions()) domain = {domain.lo.cwiseMin(p), domain.hi.cwiseMax(p)};
    domain = domain.inflated(real(2) * kernel.support());
    grid.index(fluid.positions(), kernel.support(), domain);
    grid.build_self_lists(ff);
    fb.offsets.assign(fluid.size() + 1, 0);
    fb.indices.clear();
    const auto x = fluid.positions();
    const auto m = fluid.masses();
    const auto rho = fluid.densities();
    const real w0 = kernel.value(0);
    for (std::size_t i = 0; i < fluid.size(); ++i) {
      real d = m[i] * w0;
      for (const std::uint32_t j : ff.of(i)) d += m[j] * kernel.value((x[i] - x[j]).norm());
      rho[i] = d;
    }
    accel.assign(fluid.size(), ps::vec3::Zero());
    remove.assign(fluid.size(), 0);
  }

  /// The context a policy sees in a sub-step of length dt (s).
  context_type context(real dt) {
    return context_type{fluid, boundary, ff, fb, materials, papers, kernel, accel, remove, dt, spacing, real(0), ps::vec3::Zero(), report};
  }

  /// Total pigment q, sum m_i c_i, kg (accumulated in double).
  [[nodiscard]] double total(std::size_t q) const {
    double t = 0;
    for (std::size_t i = 0; i < fluid.size(); ++i)
      t += static_cast<double>(fluid.masses()[i]) * static_cast<double>(fluid.concentration(i)[q]);
    return t;
  }
};

}  // namespace paintsph_test
