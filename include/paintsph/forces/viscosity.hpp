#pragma once
/// @file
/// viscosity::explicit_laplacian: the paper's Eq. 4, mu_v * laplacian(u), integrated explicitly.
///
/// The kernel Laplacian of Eq. 4 is replaced by the Brookshaw / Morris (1997) form
///   lap(u)_i ~ 2 sum_j (m_j / rho_j) (u_i - u_j) (x_ij . grad W_ij) / (|x_ij|^2 + 0.01 h^2),
/// the standard way to evaluate Eq. 4 in SPH: the second kernel derivative changes sign inside the
/// support and is noisy on disordered particles, while this form is stable, conserves momentum, and
/// converges to the same operator. The viscosity is kinematic (nu, m^2/s: fluid_material::kinematic_viscosity);
/// between two materials the arithmetic mean is used. Walls couple through their Akinci volume psi and
/// their velocity (no-slip when wall_friction = 1).

#include <algorithm>
#include <cmath>

#include "paintsph/core/parallel.hpp"
#include "paintsph/policies.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace viscosity {

/// Explicit viscosity. Stable for dt <= dt_factor * h^2 / nu_max (h = kernel support, dt_factor = 0.05).
class explicit_laplacian {
 public:
  static constexpr bool enabled = true;  ///< always runs
  /// Settings.
  struct settings_type {
    real wall_friction = 1;  ///< scale of the viscous coupling to walls, dimensionless, in [0, 10]; 1 = no-slip, 0 = free slip
    /// viscous limit factor in dt <= dt_factor h^2 / nu (h = support), in (0, 1]. The stability sweep
    /// (bench/sweeps/stability_sweep.cpp, docs/validation.md) finds fixed steps stable up to 0.075 h^2/nu and
    /// failing from 0.094 h^2/nu (a cube dropped into a box, nu = 0.08 and 0.3 m^2/s); 0.05 keeps a margin
    /// (the 0.125 often quoted is for the smoothing length, about half the support).
    real dt_factor = real(0.05);
    /// Throws config_error when out of range.
    void validate() const {
      validate::in_range("viscosity.wall_friction", wall_friction, real(0), real(10));
      validate::in_range("viscosity.dt_factor", dt_factor, real(1e-4), real(1));
    }
  };
  settings_type settings;  ///< settings

  /// Adds nu * lap(u) to ctx.acceleration.
  template <class Ctx>
  void apply(Ctx& ctx) const {
    auto& f = ctx.fluid;
    const auto x = f.positions();
    const auto v = f.velocities();
    const auto m = f.masses();
    const auto rho = f.densities();
    const auto mat = f.materials();
    const auto& b = ctx.boundary;
    const real h = ctx.kernel.support();
    const real eta2 = real(0.01) * h * h;
    const real wall = settings.wall_friction;
    parallel_for_each(f.size(), [&](std::size_t i) {
      const real nu_i = ctx.materials[mat[i]].kinematic_viscosity;
      vec3 acc = vec3::Zero();
      for (const std::uint32_t j : ctx.fluid_neighbors.of(i)) {
        const real nu = real(0.5) * (nu_i + ctx.materials[mat[j]].kinematic_viscosity);
        const vec3 d = x[i] - x[j];
        // d . grad W = r dW/dr (the gradient is d dW/dr / r): one square root and no gradient vector.
        const real r2 = d.squaredNorm(), r = std::sqrt(r2);
        const real w = (m[j] / rho[j]) * real(2) * nu * r * ctx.kernel.derivative(r) / (r2 + eta2);
        acc += w * (v[i] - v[j]);
      }
      if (wall > 0) {
        for (const std::uint32_t k : ctx.boundary_neighbors.of(i)) {
          const vec3 d = x[i] - b.positions[k];
          const real w = wall * b.volumes[k] * real(2) * nu_i * d.dot(ctx.kernel.gradient(d)) / (d.squaredNorm() + eta2);
          acc += w * (v[i] - b.velocities[k]);
        }
      }
      ctx.acceleration[i] += acc;
    });
  }

  /// dt_factor * h^2 / nu_max, s.
  template <class Ctx>
  [[nodiscard]] real max_dt(const Ctx& ctx) const {
    real nu = 0;
    for (const auto& mm : ctx.materials) nu = std::max(nu, mm.kinematic_viscosity);
    if (nu <= 0) return no_dt_limit;
    const real h = ctx.kernel.support();
    return settings.dt_factor * h * h / nu;
  }
};

static_assert(step_policy<explicit_laplacian>);

}  // namespace viscosity

PAINTSPH_NAMESPACE_END
