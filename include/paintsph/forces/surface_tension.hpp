#pragma once
/// @file
/// surface_tension::akinci: cohesion, curvature and boundary adhesion of Akinci, Akinci & Teschner (2013,
/// "Versatile surface tension and adhesion for SPH fluids", ACM TOG 32(6) 182), driven by the material's
/// physical surface tension gamma (fluid_material::surface_tension, N/m).
///
/// Akinci's pair force between fluid particles i and j (x_ij = x_i - x_j, r = |x_ij|) is
///   F_ij = K_ij (F_coh + F_curv),  F_coh = -g m_i m_j C(r) x_ij / r,  F_curv = -g m_i (n_i - n_j),
///   K_ij = 2 rho0 / (rho_i + rho_j)   (it strengthens the pull on the under-dense surface layer),
/// with the cohesion spline (support h) C(r) = 32 / (pi h^9) * { (h - r)^3 r^3 for h/2 < r <= h;
/// 2 (h - r)^3 r^3 - h^6 / 64 for 0 < r <= h/2; 0 otherwise } (1/m^3; repulsive below about 0.3 h) and the
/// surface normals n_i = h sum_j m_j / rho_j grad W_ij (dimensionless; ~0 inside, ~1 at the surface). Adhesion to
/// a boundary particle k of Akinci volume psi_k is F_ik = -b m_i rho0 psi_k A(r) x_ik / r with
/// A(r) = 0.007 / h^3.25 (-4 r^2 / h + 6 r - 2 h)^(1/4) for h/2 < r <= h, else 0 (1/m^3).
///
/// Akinci's g is not a surface tension: its two terms even have different units (in SI, g m_j C is an
/// acceleration only if g is in N m^3/kg^2, g n only if g is in m/s^2). This policy writes the model in a
/// unit-consistent form whose single coefficient is an acceleration scale set by the physical gamma:
///   a_i = -sum_j kappa_ij K_ij [ w_c (m_j / rho0_ij) C(r) x_ij / r + (2 m_j / (m_i + m_j)) (n_i - n_j) ],
///   kappa_ij = c_gamma gamma_ij / (rho0_ij h^2)   (m/s^2),
/// gamma_ij and rho0_ij the means of the two materials' values, w_c = settings.cohesion_weight (dimensionless;
/// Akinci's own relative weight for water in SI units, where his m_j is rho0 V_j = 1000 V_j, is w_c = 1000) and
/// c_gamma = settings.calibration. For one material of equal masses this is exactly Akinci's force with
/// g = kappa and his m_j replaced by w_c V_j. Every pair term is antisymmetric (m_i a_i(j) = -m_j a_j(i), the
/// prefactors are symmetric in i and j), so the fluid's total linear momentum is conserved.
///
/// Why kappa = c_gamma gamma / (rho0 h^2): the surface energy of either term, integrated over the surface layer
/// of a uniform fluid, is sigma = rho0 kappa h^2 f (the cohesion potential is ~1/h^2 per unit volume^2 and acts
/// over a slab of h^4 per area; the curvature term is an acceleration kappa acting over a layer h thick with n
/// varying by h / R). f depends only on w_c, h / spacing and the kernel, not on the spacing or the units, so
/// one constant c_gamma = 1 / f maps the physical gamma for every resolution. It was calibrated once on
/// Rayleigh's l = 2 oscillation period of a free drop (T = 2 pi sqrt(rho R^3 / (8 gamma))) at R = 8 spacings
/// (cubic spline, h = 2 spacings, PCISPH; docs/architecture.md, "Surface tension") and is checked against
/// Rayleigh at R = 6 and 9 spacings and against a cube relaxing into a sphere (tests/surface_tension/).
///
/// Adhesion: a_i = -sum_k kappa_i beta_k w_c psi_k A(r) x_ik / r with kappa_i = c_gamma gamma_i / (rho0_i h^2)
/// and beta_k = settings.paper_adhesion for paper particles, settings.wall_adhesion for walls (dimensionless:
/// Akinci's b / g). Adhesion is not calibrated against a contact angle; it is a model weight (0 = no pull
/// towards the boundary; then the bottom of a drop, missing the boundary's neighbours in n_i, stands like a
/// non-wetting drop).
///
/// Stability: the capillary-wave limit of Brackbill, Kothe & Zemach (1992, "A continuum method for modeling
/// surface tension", J. Comput. Phys. 100), dt <= c sqrt(rho0 s^3 / (2 pi gamma)) with s the particle spacing,
/// over the materials; c = settings.dt_factor.
///
/// Deterministic: two gather passes (normals, then forces); each particle writes only its own slots. Pair
/// vectors are step_context::separation() (the nearest image on periodic axes).

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "paintsph/core/parallel.hpp"
#include "paintsph/policies.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace surface_tension {

/// Akinci's cohesion spline C(r) for support h (m), 1/m^3; r in m. Attractive (> 0) for r > ~0.3 h, zero
/// outside (0, h].
[[nodiscard]] inline real cohesion_spline(real r, real h) noexcept {
  if (!(r > 0) || r > h) return 0;
  const real h3 = h * h * h;
  const real c = real(32) / (std::numbers::pi_v<real> * h3 * h3 * h3);
  const real a = (h - r) * r;
  const real a3 = a * a * a;
  if (2 * r > h) return c * a3;
  return c * (2 * a3 - h3 * h3 / real(64));
}

/// Akinci's adhesion spline A(r) for support h (m), 1/m^3; r in m. Non-zero only for h/2 < r <= h.
[[nodiscard]] inline real adhesion_spline(real r, real h) noexcept {
  if (!(2 * r > h) || r > h) return 0;
  const real t = std::max(real(0), -real(4) * r * r / h + real(6) * r - real(2) * h);
  return real(0.007) / std::pow(h, real(3.25)) * std::sqrt(std::sqrt(t));
}

/// The calibrated c_gamma of kappa = c_gamma gamma / (rho0 h^2) for the cubic spline at h = 2 spacings and the
/// default cohesion_weight (docs/architecture.md, "Surface tension"), dimensionless.
inline constexpr real akinci_calibration = real(0.35);

/// Akinci et al. 2013 cohesion + curvature + adhesion, scaled by the physical gamma (see the file comment).
class akinci {
 public:
  static constexpr bool enabled = true;  ///< always runs
  /// Settings.
  struct settings_type {
    /// c_gamma in kappa = c_gamma gamma / (rho0 h^2), dimensionless, in (0, 1e3]. The default maps gamma (N/m)
    /// to the physical Rayleigh period for the cubic spline at h = 2 spacings; rescale it only to exaggerate.
    real calibration = akinci_calibration;
    /// w_c, the weight of cohesion against the curvature term, dimensionless, in [0, 1e5] (Akinci's weight for
    /// water in SI units is 1000; calibration assumes the default).
    real cohesion_weight = 200;
    /// beta for paper particles: adhesion over cohesion, dimensionless, in [0, 1e3]. 0 = no wetting pull.
    real paper_adhesion = 1;
    /// beta for wall particles, dimensionless, in [0, 1e3].
    real wall_adhesion = 0;
    /// c in the capillary limit dt <= c sqrt(rho0 s^3 / (2 pi gamma)), dimensionless, in (0, 10].
    real dt_factor = real(0.5);
    /// Throws config_error when out of range.
    void validate() const {
      validate::in_range("surface_tension.calibration", calibration, real(1e-6), real(1e3));
      validate::in_range("surface_tension.cohesion_weight", cohesion_weight, real(0), real(1e5));
      validate::in_range("surface_tension.paper_adhesion", paper_adhesion, real(0), real(1e3));
      validate::in_range("surface_tension.wall_adhesion", wall_adhesion, real(0), real(1e3));
      validate::in_range("surface_tension.dt_factor", dt_factor, real(1e-4), real(10));
    }
  };
  settings_type settings;  ///< settings

  /// Adds the cohesion, curvature and adhesion accelerations (m/s^2) to ctx.acceleration.
  template <class Ctx>
  void apply(Ctx& ctx) {
    auto& f = ctx.fluid;
    const std::size_t n = f.size();
    const auto x = f.positions();
    const auto m = f.masses();
    const auto rho = f.densities();
    const auto mat = f.materials();
    const auto& b = ctx.boundary;
    const real h = ctx.kernel.support();
    normals_.resize(n);
    // Pass 1: n_i = h sum_j m_j / rho_j grad W_ij (fluid neighbours only, as in Akinci).
    parallel_for_each(n, [&](std::size_t i) {
      vec3 g = vec3::Zero();
      for (const std::uint32_t j : ctx.fluid_neighbors.of(i)) g += (m[j] / rho[j]) * ctx.kernel.gradient(ctx.separation(x[i], x[j]));
      normals_[i] = h * g;
    });
    const real scale = settings.calibration / (h * h);
    const real wc = settings.cohesion_weight;
    // Pass 2: pair forces (gather: each particle sums its own).
    parallel_for_each(n, [&](std::size_t i) {
      const fluid_material& mi = ctx.materials[mat[i]];
      vec3 acc = vec3::Zero();
      for (const std::uint32_t j : ctx.fluid_neighbors.of(i)) {
        const fluid_material& mj = ctx.materials[mat[j]];
        const real gamma = real(0.5) * (mi.surface_tension + mj.surface_tension);
        if (!(gamma > 0)) continue;
        const real rho0 = real(0.5) * (mi.rest_density + mj.rest_density);
        const vec3 d = ctx.separation(x[i], x[j]);
        const real r = d.norm();
        const real kij = real(2) * rho0 / (rho[i] + rho[j]);
        const real kappa = scale * gamma / rho0;
        vec3 term = (real(2) * m[j] / (m[i] + m[j])) * (normals_[i] - normals_[j]);
        if (r > 0) term += (wc * (m[j] / rho0) * cohesion_spline(r, h) / r) * d;
        acc -= (kappa * kij) * term;
      }
      const real kappa_i = scale * mi.surface_tension / mi.rest_density;
      if (kappa_i > 0) {
        for (const std::uint32_t k : ctx.boundary_neighbors.of(i)) {
          const real beta = b.kinds[k] == boundary_kind::paper ? settings.paper_adhesion : settings.wall_adhesion;
          if (!(beta > 0)) continue;
          const vec3 d = ctx.separation(x[i], b.positions[k]);
          const real r = d.norm();
          if (!(r > 0)) continue;
          acc -= (kappa_i * beta * wc * b.volumes[k] * adhesion_spline(r, h) / r) * d;
        }
      }
      ctx.acceleration[i] += acc;
    });
  }

  /// Capillary limit dt_factor * sqrt(rho0 s^3 / (2 pi gamma)) over the materials with gamma > 0, s.
  template <class Ctx>
  [[nodiscard]] real max_dt(const Ctx& ctx) const {
    real dt = no_dt_limit;
    const real s3 = ctx.spacing * ctx.spacing * ctx.spacing;
    for (const auto& mm : ctx.materials)
      if (mm.surface_tension > 0)
        dt = std::min(dt, settings.dt_factor * std::sqrt(mm.rest_density * s3 / (real(2) * std::numbers::pi_v<real> * mm.surface_tension)));
    return dt;
  }

  /// The normals n_i = h sum_j m_j / rho_j grad W_ij of the last apply(), dimensionless, one per fluid particle
  /// (|n_i| ~ 0 inside the fluid, ~1 at its surface); empty before the first sub-step.
  [[nodiscard]] const std::vector<vec3>& normals() const noexcept { return normals_; }

 private:
  std::vector<vec3> normals_;
};

static_assert(step_policy<akinci>);

}  // namespace surface_tension

PAINTSPH_NAMESPACE_END
