#pragma once
/// @file
/// elasticity::von_mises: the paper's elastic strain with von Mises plasticity (Eq. 5, Appendix A).
///
/// Per sub-step, for every binder particle (material with elasticity mu_e > 0):
///   1. velocity gradient G_i = sum_j V_j (u_j - u_i) (x) grad W_ij (Eq. A.4, V_j = m_j / rho_j), walls
///      included with their Akinci volume psi and velocity; optionally corrected, G_i <- G_i M_i^-1 with
///      M_i = sum_j V_j x_ji (x) grad W_ij, which makes G exact for every linear velocity field (rigid
///      rotations included) on any particle arrangement, near free surfaces too (see docs/validation.md);
///   2. elastic predictor eps <- eps + dt (G + G^T) / 2 (Eq. A.3, A.2);
///   3. plastic flow (Eq. A.5-A.7): when the Frobenius norm n of the deviator eps' exceeds the yield gamma,
///      the excess n - gamma decays along eps' by d(n)/dt = -alpha (n - gamma). It is integrated exactly
///      over the step (n - gamma <- (n - gamma) exp(-alpha dt)), so it is stable for any alpha dt; alpha
///      dt >> 1 is perfect plasticity (|eps'| capped at gamma), alpha = 0 is pure elasticity.
///   4. elastic acceleration mu_e div(eps) (Eq. 5) in the symmetric, momentum-conserving form
///        a_i = sum_j m_j (s_i + s_j) . grad W_ij + rho0_i s_i . sum_k psi_k grad W_ik,  s = mu_e eps / rho0,
///      i.e. the stress sigma = rho0 mu_e eps divided by rho0^2 like the PCISPH pressure term. Pairs where
///      neither particle is binder contribute nothing; a solvent particle next to binder feels the reaction.
///
/// Units: mu_e (fluid_material::elasticity) is a specific modulus in m^2/s^2: sigma = rho0 mu_e eps, Pa, so
/// mu_e = 2 G / rho0 for a shear modulus G. The paper's Eq. 5 carries m / (rho_i rho_j), which makes its mu_e
/// a modulus in Pa; its value enters here divided by rho0 (see table1::material()).
///
/// By default the force uses the deviator eps' only (deviatoric_force): the volumetric response of a nearly
/// incompressible liquid belongs to the pressure solver, and the trace of eps, never touched by the von
/// Mises flow, would otherwise integrate SPH divergence noise into a permanent pressure.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Eigenvalues>

#include "paintsph/core/materials.hpp"
#include "paintsph/core/parallel.hpp"
#include "paintsph/policies.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace elasticity {

/// Frobenius norm of the deviator of e, dimensionless.
[[nodiscard]] inline real deviatoric_norm(const sym3& e) noexcept {
  const real t = (e.xx + e.yy + e.zz) / real(3);
  const real a = e.xx - t, b = e.yy - t, c = e.zz - t;
  return std::sqrt(a * a + b * b + c * c + real(2) * (e.xy * e.xy + e.xz * e.xz + e.yz * e.yz));
}

/// The deviator e - tr(e)/3 I.
[[nodiscard]] inline sym3 deviator(const sym3& e) noexcept {
  const real t = (e.xx + e.yy + e.zz) / real(3);
  return {e.xx - t, e.yy - t, e.zz - t, e.xy, e.xz, e.yz};
}

/// One step of Eq. A.7 for one particle: elastic predictor with the strain rate sym(grad_u) (1/s) over dt (s),
/// then the von Mises flow with yield gamma (dimensionless) and decay alpha (1/s), integrated exactly.
[[nodiscard]] inline sym3 strain_update(const sym3& eps, const mat3& grad_u, real dt, real gamma, real alpha) noexcept {
  const sym3 d = sym3::symmetric_part(grad_u);
  sym3 e{eps.xx + dt * d.xx, eps.yy + dt * d.yy, eps.zz + dt * d.zz, eps.xy + dt * d.xy, eps.xz + dt * d.xz, eps.yz + dt * d.yz};
  const real n = deviatoric_norm(e);
  if (n > gamma && n > real(0)) {
    const real n_new = gamma + (n - gamma) * std::exp(-alpha * dt);
    const real s = n_new / n;
    const real t = (e.xx + e.yy + e.zz) / real(3);
    e = {t + s * (e.xx - t), t + s * (e.yy - t), t + s * (e.zz - t), s * e.xy, s * e.xz, s * e.yz};
  }
  return e;
}

/// Elastic strain with von Mises plasticity on binder particles (materials with elasticity > 0).
class von_mises {
 public:
  static constexpr bool enabled = true;  ///< runs every sub-step (returns at once when no material is binder)
  /// Settings.
  struct settings_type {
    bool gradient_correction = true;       ///< multiply grad u by M^-1 (exact for linear fields; see file comment)
    real min_correction_det = real(1e-3);  ///< skip the correction where det(M) is below this (too few neighbours), in [1e-6, 1]
    bool deviatoric_force = true;          ///< force from eps' only (volumetric part left to the pressure solver)
    bool wall_coupling = true;             ///< walls enter grad u (with their velocity) and take the elastic reaction
    real dt_factor = real(0.25);           ///< elastic limit dt <= dt_factor h / sqrt(mu_e_max) (h = support), in (0, 2]
    /// Monaghan (2000) artificial stress epsilon against the tensile instability: pairs add
    /// m_j (R_i + R_j) (W_ij / W(s))^4 . grad W_ij, R = -epsilon * (tensile principal part of s); 0 = off, in [0, 1]
    real artificial_stress = real(0.3);
    /// Throws config_error when out of range.
    void validate() const {
      validate::in_range("elasticity.min_correction_det", min_correction_det, real(1e-6), real(1));
      validate::in_range("elasticity.dt_factor", dt_factor, real(1e-4), real(2));
      validate::in_range("elasticity.artificial_stress", artificial_stress, real(0), real(1));
    }
  };
  settings_type settings;  ///< settings

  /// Updates the strain of every binder particle over ctx.dt and adds the elastic acceleration, m/s^2.
  template <class Ctx>
  void apply(Ctx& ctx) {
    if (!any_binder(ctx)) return;
    compute_velocity_gradients(ctx);
    update_strains(ctx);
    add_accelerations(ctx);
  }

  /// dt_factor * h / sqrt(max mu_e), s (no_dt_limit without binder).
  template <class Ctx>
  [[nodiscard]] real max_dt(const Ctx& ctx) const {
    real mu = 0;
    for (const auto& mm : ctx.materials) mu = std::max(mu, mm.elasticity);
    if (mu <= 0) return no_dt_limit;
    return settings.dt_factor * ctx.kernel.support() / std::sqrt(mu);
  }

  /// Step 1 alone: fills gradients() with grad u (1/s) of every binder particle (zero for the others).
  template <class Ctx>
  void compute_velocity_gradients(const Ctx& ctx) {
    const auto& f = ctx.fluid;
    const std::size_t n = f.size();
    grad_.resize(n);
    binder_.resize(n);
    const auto x = f.positions();
    const auto v = f.velocities();
    const auto m = f.masses();
    const auto rho = f.densities();
    const auto mat = f.materials();
    const auto& b = ctx.boundary;
    const bool walls = settings.wall_coupling;
    const bool correct = settings.gradient_correction;
    const real min_det = settings.min_correction_det;
    parallel_for_each(n, [&](std::size_t i) {
      binder_[i] = ctx.materials[mat[i]].elasticity > 0 ? 1 : 0;
      if (!binder_[i]) {
        grad_[i].setZero();
        return;
      }
      mat3 g = mat3::Zero(), mm = mat3::Zero();
      for (const std::uint32_t j : ctx.fluid_neighbors.of(i)) {
        const vec3 d = ctx.separation(x[i], x[j]);
        const vec3 gw = (m[j] / rho[j]) * ctx.kernel.gradient(d);
        g.noalias() += (v[j] - v[i]) * gw.transpose();
        mm.noalias() -= d * gw.transpose();
      }
      if (walls) {
        for (const std::uint32_t k : ctx.boundary_neighbors.of(i)) {
          const vec3 d = ctx.separation(x[i], b.positions[k]);
          const vec3 gw = b.volumes[k] * ctx.kernel.gradient(d);
          g.noalias() += (b.velocities[k] - v[i]) * gw.transpose();
          mm.noalias() -= d * gw.transpose();
        }
      }
      if (correct) {
        const real det = mm.determinant();
        if (std::abs(det) >= min_det) g = (g * mm.inverse()).eval();
      }
      grad_[i] = g;
    });
  }

  /// Step 2-3 alone: integrates the strain of every binder particle with the gradients of step 1.
  template <class Ctx>
  void update_strains(Ctx& ctx) const {
    auto& f = ctx.fluid;
    const auto eps = f.strains();
    const auto mat = f.materials();
    const real dt = ctx.dt;
    parallel_for_each(f.size(), [&](std::size_t i) {
      if (!binder_[i]) return;
      const fluid_material& mm = ctx.materials[mat[i]];
      eps[i] = strain_update(eps[i], grad_[i], dt, mm.yield_strain, mm.elastic_decay);
    });
  }

  /// Step 4 alone: adds mu_e div(eps) in the symmetric form to ctx.acceleration (uses the current strains).
  template <class Ctx>
  void add_accelerations(Ctx& ctx) {
    auto& f = ctx.fluid;
    const std::size_t n = f.size();
    const auto x = f.positions();
    const auto m = f.masses();
    const auto mat = f.materials();
    const auto eps = f.strains();
    const auto& b = ctx.boundary;
    stress_.resize(n);
    art_.resize(n);
    const real art = settings.artificial_stress;
    const real inv_w_s = art > 0 ? real(1) / ctx.kernel.value(ctx.spacing) : real(0);
    if (binder_.size() != n) {
      binder_.resize(n);
      for (std::size_t i = 0; i < n; ++i) binder_[i] = ctx.materials[mat[i]].elasticity > 0 ? 1 : 0;
    }
    const bool dev = settings.deviatoric_force;
    parallel_for_each(n, [&](std::size_t i) {
      const fluid_material& mm = ctx.materials[mat[i]];
      if (!binder_[i]) {
        stress_[i].setZero();
        art_[i].setZero();
        return;
      }
      const sym3 e = dev ? deviator(eps[i]) : eps[i];
      stress_[i] = (mm.elasticity / mm.rest_density) * e.matrix();
      if (art > 0) {
        // Tensile (positive) principal parts only, scaled by -epsilon.
        const Eigen::SelfAdjointEigenSolver<mat3> es(stress_[i]);
        const vec3 lam = es.eigenvalues().cwiseMax(real(0)) * (-art);
        art_[i] = es.eigenvectors() * lam.asDiagonal() * es.eigenvectors().transpose();
      } else {
        art_[i].setZero();
      }
    });
    const bool walls = settings.wall_coupling;
    parallel_for_each(n, [&](std::size_t i) {
      vec3 a = vec3::Zero();
      const bool bi = binder_[i] != 0;
      for (const std::uint32_t j : ctx.fluid_neighbors.of(i)) {
        if (!bi && !binder_[j]) continue;
        const vec3 d = ctx.separation(x[i], x[j]);
        const vec3 gw = ctx.kernel.gradient(d);
        a.noalias() += m[j] * ((stress_[i] + stress_[j]) * gw);
        if (art > 0) {
          const real q = ctx.kernel.value(d.norm()) * inv_w_s;
          const real q2 = q * q;
          a.noalias() += (m[j] * q2 * q2) * ((art_[i] + art_[j]) * gw);
        }
      }
      if (bi && walls) {
        vec3 gs = vec3::Zero();
        for (const std::uint32_t k : ctx.boundary_neighbors.of(i))
          gs += b.volumes[k] * ctx.kernel.gradient(ctx.separation(x[i], b.positions[k]));
        a.noalias() += ctx.rest_density(i) * (stress_[i] * gs);
      }
      ctx.acceleration[i] += a;
    });
  }

  /// Velocity gradients of the last compute_velocity_gradients(), 1/s, one per fluid particle.
  [[nodiscard]] std::span<const mat3> gradients() const noexcept { return grad_; }

 private:
  template <class Ctx>
  static bool any_binder(const Ctx& ctx) noexcept {
    for (const auto& mm : ctx.materials)
      if (mm.elasticity > 0) return true;
    return false;
  }

  std::vector<mat3> grad_;
  std::vector<mat3> stress_, art_;
  std::vector<std::uint8_t> binder_;
};

static_assert(step_policy<von_mises>);

}  // namespace elasticity

PAINTSPH_NAMESPACE_END
