#pragma once
/// @file
/// viscosity::implicit: backward Euler for the viscous term (Weiler et al. 2018), no time-step limit.
///
/// With the central operator of viscosity::explicit_laplacian (same pair weights, same wall coupling;
/// a_i = -sum_j nu_ij w_ij c_ij (x_ij x_ij^T)(v_i - v_j) - wall nu_i sum_k psi_k c_ik (x_ik x_ik^T)(v_i - v_k),
/// w_ij = 2 m_j / (rho_i + rho_j), c_ij = central_coefficient() >= 0), apply() solves
///   (I - dt L) v_new = v + dt a,     a = ctx.acceleration on entry (gravity and earlier forces),
/// and sets ctx.acceleration to (v_new - v) / dt, so the rest of the pipeline (pressure, integration) is
/// unchanged. Row i is multiplied by the particle mass m_i, which makes the system symmetric positive definite:
///   m_i v_i + dt sum_j B_ij (v_i - v_j) + dt m_i wall nu_i sum_k psi_k c_ik x_ik x_ik^T v_i
///     = m_i (v_i + dt a_i) + dt m_i wall nu_i sum_k psi_k c_ik x_ik x_ik^T v_k,
///   B_ij = (2 m_i m_j / (rho_i + rho_j)) nu_ij c_ij x_ij x_ij^T = B_ji (3x3, positive semi-definite),
/// i.e. M + dt K with K a sum of positive semi-definite pair blocks. (Weiler's m_j / rho_j weight needs the
/// row scaling V_i instead; the symmetric weight conserves the mass-weighted momenta for any densities.)
/// The pair blocks differ per pair, so the three velocity components are coupled: the solve is matrix-free
/// conjugate gradients over vec3 unknowns with a block-Jacobi preconditioner (the inverse of each particle's
/// 3x3 diagonal block m_i I + dt sum_j B_ij + wall part). Each pair stores one scalar dt m_i w_ij nu_ij c_ij;
/// x_ij is re-formed from the positions in every product. The exact solution conserves the linear and angular
/// momentum of the right-hand side (every pair term is central and antisymmetric); the CG residual
/// (tolerance) bounds what a solve leaves.
///
/// Warm start: from the previous sub-step's viscous acceleration (v0 = v + dt a + dt a_visc,prev, matched by
/// particle id across reordering and removal) or from v + dt a. Stops when ||r|| <= tolerance ||b|| (2-norms of
/// the mass-scaled system) after at least min_iterations, or at max_iterations. Iterations go to
/// ctx.report.viscosity_iterations; last_solve() has the residual and whether it converged.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/LU>

#include "paintsph/core/parallel.hpp"
#include "paintsph/core/storage.hpp"
#include "paintsph/forces/viscosity.hpp"
#include "paintsph/policies.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace viscosity {

/// How the implicit solve picks its first guess.
enum class warm_start : std::uint8_t {
  previous = 0,  ///< v + dt a + dt * (previous viscous acceleration of the same particle)
  current = 1,   ///< v + dt a (velocity after the other forces)
};

/// What one implicit solve did.
struct implicit_solve_info {
  std::size_t iterations = 0;  ///< CG iterations
  real residual = 0;           ///< final ||r|| / ||b||, dimensionless
  bool converged = true;       ///< residual <= tolerance

  /// Lists the members for save_state() (the struct has padding, which is not saved).
  template <class Archive>
  void state(Archive& a) {
    a(iterations, residual, converged);
  }
};

/// Implicit (backward Euler) viscosity, unconditionally stable; max_dt() = no_dt_limit.
class implicit {
 public:
  static constexpr bool enabled = true;  ///< always runs
  /// Settings.
  struct settings_type {
    real wall_friction = 1;                   ///< scale of the viscous coupling to walls, in [0, 10]; 1 = no-slip
    real tolerance = real(1e-4);              ///< relative residual ||r|| / ||b||, in [1e-10, 0.5] (float reaches about 1e-6)
    std::size_t min_iterations = 1;           ///< at least this many CG iterations, in [0, max_iterations]
    std::size_t max_iterations = 100;         ///< cap, in [1, 10000]
    warm_start start = warm_start::previous;  ///< first guess
    /// as explicit_laplacian::settings_type::lattice_calibrated: lattice_central_factor() (true) or 10 (false)
    bool lattice_calibrated = true;
    /// Throws config_error when out of range.
    void validate() const {
      validate::in_range("viscosity.wall_friction", wall_friction, real(0), real(10));
      validate::in_range("viscosity.tolerance", tolerance, real(1e-10), real(0.5));
      validate::in_range("viscosity.max_iterations", max_iterations, std::size_t{1}, std::size_t{10000});
      validate::in_range("viscosity.min_iterations", min_iterations, std::size_t{0}, max_iterations);
    }
  };
  settings_type settings;  ///< settings

  /// Solves for the viscous velocity and replaces ctx.acceleration by (v_new - v) / dt.
  template <class Ctx>
  void apply(Ctx& ctx) {
    auto& f = ctx.fluid;
    const std::size_t n = f.size();
    info_ = {};
    if (n == 0 || !(ctx.dt > 0)) return;
    const real dt = ctx.dt;
    const auto x = f.positions();
    const auto v = f.velocities();
    const auto m = f.masses();
    const auto rho = f.densities();
    const auto mat = f.materials();
    const auto& b = ctx.boundary;
    const auto& nl = ctx.fluid_neighbors;
    const real h = ctx.kernel.support();
    const real eta2 = real(0.01) * h * h;
    const real wall = settings.wall_friction;
    const real factor = settings.lattice_calibrated ? lattice_central_factor(ctx.kernel, ctx.spacing) : isotropic_central_factor;

    coef_.resize(nl.indices.size());
    diag_.resize(n);
    inv_diag_.resize(n);
    rhs_.resize(n);
    sol_.resize(n);
    r_.resize(n);
    z_.resize(n);
    p_.resize(n);
    q_.resize(n);
    // Pair weights dt m_i w_ij nu_ij c_ij, the 3x3 diagonal blocks, their inverses and the right-hand side.
    parallel_for_each(n, [&](std::size_t i) {
      const real nu_i = ctx.materials[mat[i]].kinematic_viscosity;
      mat3 off = mat3::Zero();
      const std::uint32_t begin = nl.offsets[i], end = nl.offsets[i + 1];
      for (std::uint32_t e = begin; e < end; ++e) {
        const std::uint32_t j = nl.indices[e];
        const real nu = real(0.5) * (nu_i + ctx.materials[mat[j]].kinematic_viscosity);
        const vec3 d = ctx.separation(x[i], x[j]);
        const real c = central_coefficient(ctx.kernel, d.squaredNorm(), eta2, factor);
        // 2 m_i m_j / (rho_i + rho_j) in one symmetric expression, so that coef_ of (i, j) and (j, i) are equal bit for bit.
        const real w = dt * (real(2) * (m[i] * m[j]) / (rho[i] + rho[j])) * nu * c;
        coef_[e] = w;
        off += w * (d * d.transpose());
      }
      mat3 wall_block = mat3::Zero();
      vec3 wall_rhs = vec3::Zero();
      if (wall > 0) {
        for (const std::uint32_t k : ctx.boundary_neighbors.of(i)) {
          const vec3 d = ctx.separation(x[i], b.positions[k]);
          const real c = wall * nu_i * b.volumes[k] * central_coefficient(ctx.kernel, d.squaredNorm(), eta2, factor);
          const mat3 dd = c * (d * d.transpose());
          wall_block += dd;
          wall_rhs += dd * b.velocities[k];
        }
      }
      const real mi = m[i];
      diag_[i] = mi * mat3::Identity() + off + (dt * mi) * wall_block;
      // Inverted as (D / m_i)^-1 / m_i: D / m_i = I + (positive semi-definite) has det >= 1, while det D ~ m_i^3
      // underflows for the light particles absorption leaves (a 1e-13 kg particle). A massless row is all zero.
      inv_diag_[i] = mi > 0 ? mat3((diag_[i] / mi).inverse() / mi) : mat3::Zero();
      const vec3 vstar = v[i] + dt * ctx.acceleration[i];
      rhs_[i] = mi * vstar + (dt * mi) * wall_rhs;
      sol_[i] = vstar;
    });
    if (settings.start == warm_start::previous) add_previous_guess(f, dt);

    auto matvec = [&](const std::vector<vec3>& in, std::vector<vec3>& out) {
      parallel_for_each(n, [&](std::size_t i) {
        vec3 s = diag_[i] * in[i];
        const std::uint32_t begin = nl.offsets[i], end = nl.offsets[i + 1];
        for (std::uint32_t e = begin; e < end; ++e) {
          const std::uint32_t j = nl.indices[e];
          const vec3 d = ctx.separation(x[i], x[j]);
          s -= (coef_[e] * d.dot(in[j])) * d;
        }
        out[i] = s;
      });
    };
    auto dot = [&](const std::vector<vec3>& a, const std::vector<vec3>& c) {
      return parallel_reduce_each(
          n, real(0), [&](std::size_t i) { return a[i].dot(c[i]); }, [](real s, real t) { return s + t; });
    };

    const real bnorm = std::sqrt(dot(rhs_, rhs_));
    matvec(sol_, q_);
    parallel_for_each(n, [&](std::size_t i) {
      r_[i] = rhs_[i] - q_[i];
      z_[i] = inv_diag_[i] * r_[i];
      p_[i] = z_[i];
    });
    real rz = dot(r_, z_);
    real rnorm = std::sqrt(dot(r_, r_));
    const real target = settings.tolerance * bnorm;
    std::size_t it = 0;
    while (it < settings.max_iterations && (rnorm > target || it < settings.min_iterations)) {
      if (!(rnorm > 0)) break;
      matvec(p_, q_);
      const real pq = dot(p_, q_);
      if (!(pq > 0)) break;  // breakdown (exact solution reached or round-off)
      const real alpha = rz / pq;
      parallel_for_each(n, [&](std::size_t i) {
        sol_[i] += alpha * p_[i];
        r_[i] -= alpha * q_[i];
        z_[i] = inv_diag_[i] * r_[i];
      });
      const real rz_new = dot(r_, z_);
      rnorm = std::sqrt(dot(r_, r_));
      ++it;
      if (!(rz > 0)) break;
      const real beta = rz_new / rz;
      rz = rz_new;
      parallel_for_each(n, [&](std::size_t i) { p_[i] = z_[i] + beta * p_[i]; });
    }
    info_.iterations = it;
    info_.residual = bnorm > 0 ? rnorm / bnorm : real(0);
    info_.converged = rnorm <= target || !(bnorm > 0);
    ctx.report.viscosity_iterations += it;

    // Replace the acceleration and remember the viscous part for the next warm start.
    const auto ids = f.ids();
    if (prev_accel_.size() < f.id_count()) {
      reserve_growing(prev_accel_, f.id_count());
      prev_accel_.resize(f.id_count(), vec3::Zero());
    }
    const real inv_dt = real(1) / dt;
    parallel_for_each(n, [&](std::size_t i) {
      const vec3 a_new = (sol_[i] - v[i]) * inv_dt;
      prev_accel_[ids[i]] = a_new - ctx.acceleration[i];
      ctx.acceleration[i] = a_new;
    });
  }

  /// No limit: backward Euler is unconditionally stable.
  template <class Ctx>
  [[nodiscard]] real max_dt(const Ctx&) const noexcept {
    return no_dt_limit;
  }

  /// What the last apply() did.
  [[nodiscard]] const implicit_solve_info& last_solve() const noexcept { return info_; }

  /// Lists what this policy carries from one sub-step to the next, for save_state() and restore_state()
  /// (core/state_archive.hpp).
  template <class Archive>
  void state(Archive& a) {
    a(prev_accel_, info_);
  }

 private:
  // sol_ += dt * previous viscous acceleration of the same particle, stored by id: ids are never reused and every
  // id below prev_accel_.size() that is present now was present at the last solve (later ids are larger).
  void add_previous_guess(const particle_set& f, real dt) {
    const auto ids = f.ids();
    parallel_for_each(ids.size(), [&](std::size_t i) {
      if (ids[i] < prev_accel_.size()) sol_[i] += dt * prev_accel_[ids[i]];
    });
  }

  std::vector<real> coef_;
  std::vector<mat3> diag_, inv_diag_;
  std::vector<vec3> rhs_, sol_, r_, z_, p_, q_;
  std::vector<vec3> prev_accel_;  // the viscous acceleration of the last solve, by particle id
  implicit_solve_info info_;
};

static_assert(step_policy<implicit>);

}  // namespace viscosity

PAINTSPH_NAMESPACE_END
