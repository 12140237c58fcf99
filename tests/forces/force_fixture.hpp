#pragma once
// A hand-built step context for testing force policies on fixed particle arrangements, without the
// simulation's pipeline: particles at given positions, densities from the SPH sum, neighbour lists.
#include <random>
#include <vector>

#include <paintsph/paintsph.hpp>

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

/// Fluid particles (one material), optional boundary particles, lists and densities.
struct fixture {
  real spacing;
  ps::kernels::cubic_spline kernel;
  std::vector<ps::fluid_material> materials;
  ps::particle_set fluid;
  ps::boundary_set boundary;
  ps::neighbor::neighbor_lists ff, fb;
  std::vector<vec3> accel;
  std::vector<std::uint8_t> remove;
  ps::step_report report;
  ps::aabb domain;

  fixture(const std::vector<vec3>& x, real s, ps::fluid_material mat, const std::vector<vec3>& walls = {})
      : spacing(s), kernel(2 * s), materials{std::move(mat)} {
    const real mass = ps::calibrated_mass(kernel, s, materials[0].rest_density);
    for (const auto& p : x) fluid.add(p, mass, 0);
    for (const auto& p : walls) boundary.add(p, ps::boundary_kind::wall);
    ps::aabb box{x.front(), x.front()};
    for (const auto& p : x) box = box.merged({p, p});
    for (const auto& p : walls) box = box.merged({p, p});
    domain = box.inflated(4 * s);
    refresh();
  }

  /// Rebuilds neighbour lists, boundary volumes and densities for the current positions.
  void refresh() {
    ps::neighbor::uniform_grid g;
    g.index(fluid.positions(), kernel.support(), domain);
    g.build_self_lists(ff);
    if (boundary.size() > 0) {
      ps::neighbor::uniform_grid bg;
      bg.index(boundary.positions, kernel.support(), domain);
      ps::neighbor::neighbor_lists bb;
      bg.build_self_lists(bb);
      for (std::size_t i = 0; i < boundary.size(); ++i) {
        real sum = kernel.value(0);
        for (const auto j : bb.of(i)) sum += kernel.value((boundary.positions[i] - boundary.positions[j]).norm());
        boundary.volumes[i] = real(1) / sum;
      }
      bg.build_query_lists(fluid.positions(), fb);
    } else {
      fb.offsets.assign(fluid.size() + 1, 0);
      fb.indices.clear();
    }
    const auto xs = fluid.positions();
    const auto m = fluid.masses();
    const auto rho = fluid.densities();
    for (std::size_t i = 0; i < fluid.size(); ++i) {
      real d = m[i] * kernel.value(0);
      for (const auto j : ff.of(i)) d += m[j] * kernel.value((xs[i] - xs[j]).norm());
      for (const auto k : fb.of(i))
        d += materials[0].rest_density * boundary.volumes[k] * kernel.value((xs[i] - boundary.positions[k]).norm());
      rho[i] = d;
    }
    accel.assign(fluid.size(), vec3::Zero());
    remove.assign(fluid.size(), 0);
  }

  /// A context with time step dt.
  ps::step_context<ps::kernels::cubic_spline> context(real dt) {
    return {fluid, boundary, ff, fb, materials, {}, kernel, accel, remove, dt, spacing, 0, vec3::Zero(), report};
  }

  /// Minimum over particles i of the distance to the block's outside (for interior selections), m.
  [[nodiscard]] std::size_t neighbor_count(std::size_t i) const { return ff.of(i).size() + fb.of(i).size(); }
};

}  // namespace forces_test
