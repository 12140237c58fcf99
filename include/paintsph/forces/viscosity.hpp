#pragma once
/// @file
/// viscosity::explicit_laplacian: the paper's Eq. 4, mu_v * laplacian(u), integrated explicitly.
///
/// The kernel Laplacian of Eq. 4 is replaced by the central pair form of Monaghan (2005, "Smoothed particle
/// hydrodynamics", Rep. Prog. Phys. 68) and Weiler et al. (2018, "A physically consistent implicit viscosity
/// solver for SPH fluids", Comput. Graph. Forum 37)
///   a_i = 2 (d + 2) sum_j nu_ij (2 m_j / (rho_i + rho_j)) ((v_i - v_j) . x_ij) / (|x_ij|^2 + 0.01 h^2) grad W_ij,
/// d = 3, so 2 (d + 2) = 10 (calibrated on the lattice by default, see lattice_central_factor()). It approximates nu (lap v + 2 grad div
/// v), which is nu lap v for a divergence-free flow (Espanol & Revenga 2003). Each pair force lies along x_ij and is equal and opposite on
/// i and j (the weight 2 m_i m_j / (rho_i + rho_j) is symmetric), so linear and angular momentum are conserved exactly for any densities,
/// and a rigid motion (v_i - v_j = omega x x_ij) gives exactly zero: a spinning blob keeps spinning. The component-wise Brookshaw form used
/// before, 2 sum_j V_j (v_i - v_j)(x_ij . grad W)/(r^2 + 0.01 h^2), has non-central pair forces: a free blob spinning at 5 rad/s at
/// nu = 0.01 m^2/s kept 0.71 rad/s after 20 ms (issue 16); in tests/forces/angular_momentum_test.cpp (spacing 2 mm, pressure::none)
/// its L/I falls to 0.003 rad/s in 20 ms, while the central form keeps L to 7e-6 over 0.1 s. Where the density is uniform, the
/// weight is Weiler's m_j / rho_j.
///
/// The viscosity is kinematic (nu, m^2/s: fluid_material::kinematic_viscosity); between two materials the
/// arithmetic mean nu_ij = (nu_i + nu_j) / 2 is used. Walls couple through the same central term with their
/// Akinci volume psi_k in place of the weight and their velocity v_k (scaled by wall_friction; 1 = no-slip).

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "paintsph/core/parallel.hpp"
#include "paintsph/neighbor/pair_sums.hpp"
#include "paintsph/policies.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace viscosity {

/// The factor 2 (d + 2) of the central viscosity term for d = 3 in an isotropic neighbourhood, dimensionless.
inline constexpr real isotropic_central_factor = 10;

/// The factor K that replaces 2 (d + 2) when the central operator is calibrated on the prototype lattice
/// (cubic lattice of the given spacing, m, the kernel's support h): K is chosen so that a shear flow along a
/// lattice axis, u_x = y^2 / 2, gets exactly lap u = 1 at a lattice site, with the lattice volume
/// 1 / sum_j W(x_j) (as calibrated_mass() uses) and the 0.01 h^2 regularisation included. The fourth moment
/// sum_j F x_j^2 y_j^2 of a cubic lattice is smaller than the isotropic one: with h = 2 spacings the literature
/// factor 10 gives shear waves 0.70 nu k^2 (and compression waves 3.55 instead of 3 nu k^2), K = 14.3 gives
/// 0.998 nu k^2 on the lattice and 1.04, 1.12, 1.20 nu k^2 on lattices jittered by 0.1, 0.2, 0.3 spacings
/// (instantaneous rates in the interior of a 14 x 40 x 14 block, lambda = 40 spacings; the time-integrated decay
/// at lambda = 20 spacings is 0.992 with K and 0.693 with 10,
/// tests/forces/shear_wave_test.cpp). K tends to 10 as h / spacing grows (10.7 at 3, 10.5 at 4 spacings).
/// Below about h = 1.6 spacings the lattice has almost no diagonal neighbours and K would run away (158 at
/// 1.5), so K is clamped to [10, 20] (20 when no lattice neighbour is off the axes); it is 10 when spacing <= 0.
template <class Kernel>
[[nodiscard]] real lattice_central_factor(const Kernel& kernel, real spacing) {
  const double h = static_cast<double>(kernel.support()), s = static_cast<double>(spacing);
  if (!(s > 0) || !(h > 0)) return isotropic_central_factor;
  const double eta2 = 0.01 * h * h;
  const int n = static_cast<int>(std::ceil(h / s));
  double wsum = 0, moment = 0;
  for (int k = -n; k <= n; ++k)
    for (int j = -n; j <= n; ++j)
      for (int i = -n; i <= n; ++i) {
        const double x = i * s, y = j * s, z = k * s, r2 = x * x + y * y + z * z;
        if (r2 >= h * h) continue;
        const double r = std::sqrt(r2);
        wsum += static_cast<double>(kernel.value(static_cast<real>(r)));
        if (r2 > 0) moment += -static_cast<double>(kernel.derivative(static_cast<real>(r))) / r * x * x * y * y / (r2 + eta2);
      }
  if (!(moment > 0) || !(wsum > 0)) return 2 * isotropic_central_factor;
  return std::clamp(static_cast<real>(2 * wsum / moment), isotropic_central_factor, 2 * isotropic_central_factor);
}

/// The central pair coefficient c = -K (dW/dr / r) / (r^2 + eta2) of a pair at squared distance r2
/// (m^2), 1/m^7, >= 0; 0 outside (0, h). The pair's acceleration on i is
/// -nu w c ((v_i - v_j) . x_ij) x_ij with w the pair's volume weight (m^3) and nu its viscosity (m^2/s).
/// @param eta2 regularisation 0.01 h^2, m^2
/// @param factor K: isotropic_central_factor or lattice_central_factor(), dimensionless
template <class Kernel>
[[nodiscard]] real central_coefficient(const Kernel& kernel, real r2, real eta2, real factor) noexcept {
  const real h = kernel.support();
  if (!(r2 > 0) || r2 >= h * h) return 0;
  const real r = std::sqrt(r2);
  return -factor * kernel.derivative(r) / (r * (r2 + eta2));
}

/// Volume weight 2 m_j / (rho_i + rho_j) of a fluid pair, m^3; equal to m_j / rho_j at uniform density,
/// and m_i times it is symmetric in i and j.
[[nodiscard]] inline real pair_volume(real m_j, real rho_i, real rho_j) noexcept { return real(2) * m_j / (rho_i + rho_j); }

/// Explicit central viscosity. Stable for dt <= dt_factor * h^2 / nu_max (h = kernel support).
class explicit_laplacian {
 public:
  static constexpr bool enabled = true;  ///< always runs
  /// Settings.
  struct settings_type {
    real wall_friction = 1;  ///< scale of the viscous coupling to walls, dimensionless, in [0, 10]; 1 = no-slip, 0 = free slip
    /// viscous limit factor in dt <= dt_factor h^2 / nu (h = support), in (0, 1]. For the central operator at
    /// h = 2 spacings (lattice-calibrated factor 14.3) the largest eigenvalue of the discrete operator on a 16^3
    /// block, by power iteration, puts forward Euler's limit 2 / lambda_max at 0.0234 h^2/nu (0.0231 jittered
    /// by 0.1 spacing; the previous Brookshaw operator: 0.084). Fixed steps of the stability sweep's scene (an
    /// 8^3 cube, spacing 5 mm, dropped 1 cm into a box, 400 sub-steps) are stable up to 0.0225 h^2/nu and
    /// fail (energy growth) from 0.025 h^2/nu, for nu = 0.08 and 0.3 m^2/s and the Pollock binder; 0.015 keeps
    /// the margin 1.5 the previous default (0.05 against 0.075) had.
    real dt_factor = real(0.015);
    /// true: the factor 2 (d + 2) = 10 is replaced by lattice_central_factor() (14.3 at h = 2 spacings), so
    /// that shear along the initial lattice has the right viscosity; false: the literature factor 10.
    bool lattice_calibrated = true;
    /// Throws config_error when out of range.
    void validate() const {
      validate::in_range("viscosity.wall_friction", wall_friction, real(0), real(10));
      validate::in_range("viscosity.dt_factor", dt_factor, real(1e-4), real(1));
    }
  };
  settings_type settings;  ///< settings

  /// Adds the central viscous acceleration (m/s^2) to ctx.acceleration.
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
    const real factor = settings.lattice_calibrated ? lattice_central_factor(ctx.kernel, ctx.spacing) : isotropic_central_factor;
    // The cubic spline without periodic axes: the library's compiled loop (neighbor/pair_sums.hpp).
    if constexpr (std::is_same_v<std::remove_cvref_t<decltype(ctx.kernel)>, kernels::cubic_spline>) {
      if (neighbor::uses_compiled_pair_sums(ctx)) {
        neighbor::viscosity_acceleration(ctx.kernel, {neighbor::density_inputs_of(ctx, x), v, rho, b.velocities, wall, factor},
                                         ctx.acceleration);
        return;
      }
    }
    parallel_for_each(f.size(), [&](std::size_t i) {
      const real nu_i = ctx.materials[mat[i]].kinematic_viscosity;
      vec3 acc = vec3::Zero();
      for (const std::uint32_t j : ctx.fluid_neighbors.of(i)) {
        const real nu = real(0.5) * (nu_i + ctx.materials[mat[j]].kinematic_viscosity);
        const vec3 d = ctx.separation(x[i], x[j]);
        const real c = central_coefficient(ctx.kernel, d.squaredNorm(), eta2, factor);
        acc -= (nu * pair_volume(m[j], rho[i], rho[j]) * c * d.dot(v[i] - v[j])) * d;
      }
      if (wall > 0) {
        for (const std::uint32_t k : ctx.boundary_neighbors.of(i)) {
          const vec3 d = ctx.separation(x[i], b.positions[k]);
          const real c = central_coefficient(ctx.kernel, d.squaredNorm(), eta2, factor);
          acc -= (wall * nu_i * b.volumes[k] * c * d.dot(v[i] - b.velocities[k])) * d;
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
