#pragma once
/// @file
/// The conservative pairwise Laplacian shared by the diffusion policies (fick.hpp, curvature_fick.hpp).
///
/// Fick's second law (the paper's Eq. 6, Appendix B) dc/dt = div(D grad c) is evaluated with the Brookshaw /
/// Cleary-Monaghan form instead of the kernel Laplacian of Eq. 7 (which changes sign inside the support and
/// is noisy on disordered particles):
///
///   dc_i/dt = sum_j b_ij D_ij (c_i - c_j),
///   b_ij    = m_j (1/rho_i + 1/rho_j) (x_ij . grad W_ij) / (|x_ij|^2 + 0.01 h^2)   (1/m^2, <= 0).
///
/// For equal densities b_ij = 2 (m_j/rho_j) (x_ij . grad W_ij)/(|x_ij|^2 + 0.01 h^2), the textbook form. The
/// density factor is symmetrised so that m_i b_ij = m_j b_ji: the pigment mass flux i -> j is exactly minus the
/// flux j -> i, and sum_i m_i c_i is conserved to round-off whatever the densities and masses. D_ij must be
/// symmetric (the policies use a harmonic mean between materials).
///
/// Explicit Euler with sub-step dt is monotone (no new extrema, c stays in [min, max] of the old field) when
/// dt * sum_j |b_ij D_ij| <= 1 for every particle; the policies keep dt under half of that bound and under
/// dt_factor h^2 / D_max.
///
/// Walls and paper are impermeable to pigment here (no flux to boundary particles): deposition on paper is
/// the absorption policy's business.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "paintsph/core/parallel.hpp"
#include "paintsph/core/particle_set.hpp"
#include "paintsph/core/vec.hpp"
#include "paintsph/neighbor/uniform_grid.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace diffusion {

/// Harmonic mean 2ab/(a+b) of two non-negative diffusivities (0 when either is 0), as for conductances in series.
[[nodiscard]] inline real harmonic_mean(real a, real b) noexcept {
  const real s = a + b;
  return s > real(0) ? real(2) * a * b / s : real(0);
}

/// Per-particle scratch of build_pair_coefficients (kept by the policies so a sub-step allocates nothing).
struct pair_scratch {
  std::vector<real> alpha;    ///< renormalisation factor per particle, dimensionless
  std::vector<real> inv_rho;  ///< 1 / density per particle, m^3/kg
};

/// Builds the pair coefficients b_ij (1/m^2, <= 0; see the file comment), one per entry of
/// ctx.fluid_neighbors.indices, into `b`, each multiplied by scale(i, j) (for example a pair diffusivity;
/// it must be symmetric in i and j, and >= 0). Returns max_i sum_j |b_ij| (the monotonicity bound is 1 / that).
/// Uses the current positions and densities of ctx.fluid. If `grad_weight` is not null it also receives
/// (m_j / rho_j) W'(r_ij) / r_ij per pair (1/m^4 m^3), so that grad c_i = sum_j grad_weight_ij (c_j - c_i) x_ij.
///
/// With `renormalize`, b_ij is also scaled by (alpha_i + alpha_j)/2, alpha_i = 3 / tr M_i with
/// M_i = -1/2 sum_j b_ij x_ij x_ij^T (which is the identity for a full, ordered neighbourhood), clamped to
/// [1/2, 2]. This makes the operator exact for quadratic fields on average over directions: on jittered
/// particles the plain sum under-estimates the Laplacian by several percent (11% at a uniform jitter of
/// +-0.25 spacing, measured), and at a free surface, where half the neighbours are missing, by about half.
/// The factor is symmetric, so conservation and monotonicity are unaffected.
template <class Ctx, class PairScale>
real build_pair_coefficients(const Ctx& ctx, std::vector<real>& b, bool renormalize, pair_scratch& scratch, PairScale&& scale,
                             std::vector<real>* grad_weight = nullptr) {
  const auto& f = ctx.fluid;
  const auto x = f.positions();
  const auto m = f.masses();
  const auto rho = f.densities();
  const auto& nl = ctx.fluid_neighbors;
  const real h = ctx.kernel.support();
  const real eta2 = real(0.01) * h * h;
  b.resize(nl.pairs());
  if (grad_weight != nullptr) grad_weight->resize(nl.pairs());
  scratch.alpha.resize(f.size());
  scratch.inv_rho.resize(f.size());
  real* const alpha = scratch.alpha.data();
  real* const inv_rho = scratch.inv_rho.data();
  real* const gw = grad_weight != nullptr ? grad_weight->data() : nullptr;
  parallel_for_each(f.size(), [&](std::size_t i) { inv_rho[i] = real(1) / rho[i]; });
  parallel_for_each(f.size(), [&](std::size_t i) {
    const real inv_rho_i = inv_rho[i];
    const vec3 xi = x[i];
    real trace = 0;
    for (std::uint32_t p = nl.offsets[i]; p < nl.offsets[i + 1]; ++p) {
      const std::uint32_t j = nl.indices[p];
      const real r2 = ctx.separation(xi, x[j]).squaredNorm();
      const real r = std::sqrt(r2);
      const real dw = ctx.kernel.derivative(r);                                  // <= 0, 0 outside the support
      const real bp = m[j] * (inv_rho_i + inv_rho[j]) * (r * dw) / (r2 + eta2);  // r W'(r) = x_ij . grad W_ij
      b[p] = bp;
      trace -= bp * r2;
      if (gw != nullptr) gw[p] = r > real(0) ? m[j] * inv_rho[j] * dw / r : real(0);
    }
    trace *= real(0.5);
    alpha[i] = !renormalize ? real(1) : trace > real(1.5) ? std::clamp(real(3) / trace, real(0.5), real(2)) : real(2);
  });
  // Each particle's row is visited exactly once; it writes only its own slots.
  return parallel_reduce_each(
      f.size(), real(0),
      [&](std::size_t i) {
        real row = 0;
        const real ai = alpha[i];
        for (std::uint32_t p = nl.offsets[i]; p < nl.offsets[i + 1]; ++p) {
          const std::uint32_t j = nl.indices[p];
          const real bp = b[p] * (real(0.5) * (ai + alpha[j])) * scale(i, std::size_t{j});
          b[p] = bp;
          row += std::abs(bp);
        }
        return row;
      },
      [](real u, real v) { return std::max(u, v); });
}

/// build_pair_coefficients without a pair scale (scale = 1).
template <class Ctx>
real build_pair_coefficients(const Ctx& ctx, std::vector<real>& b, bool renormalize, pair_scratch& scratch) {
  return build_pair_coefficients(ctx, b, renormalize, scratch, [](std::size_t, std::size_t) { return real(1); });
}

/// Largest over particles of sum_j |coef_ij| (1/s when coef includes D): 1 / this is the monotonicity bound.
[[nodiscard]] inline real max_row_sum(const neighbor::neighbor_lists& nl, std::span<const real> coef) {
  const std::size_t n = nl.queries();
  return parallel_reduce_each(
      n, real(0),
      [&](std::size_t i) {
        real s = 0;
        for (std::uint32_t p = nl.offsets[i]; p < nl.offsets[i + 1]; ++p) s += std::abs(coef[p]);
        return s;
      },
      [](real u, real v) { return std::max(u, v); });
}

/// Number of equal sub-cycles that keep each one within `limit` seconds: ceil(dt / limit), at least 1.
[[nodiscard]] inline std::size_t subcycle_count(real dt, real limit) noexcept {
  if (!(limit > real(0)) || !(dt > real(0))) return 1;
  const double n = std::ceil(static_cast<double>(dt) / static_cast<double>(limit) * (1.0 - 1e-6));
  return n < 1.0 ? std::size_t{1} : static_cast<std::size_t>(n);
}

/// Concentrations whose magnitude falls below this are flushed to 0 by the update: the far tails of a
/// Gaussian otherwise decay into subnormal numbers, whose arithmetic is ~100x slower on x86. The pigment
/// lost is below 1e-30 per particle, far under float round-off.
inline constexpr real flush_threshold = real(1e-30);

/// c, or 0 when |c| < flush_threshold.
[[nodiscard]] inline real flush_tiny(real c) noexcept { return std::abs(c) < flush_threshold ? real(0) : c; }

/// c + delta, flushed (flush_tiny). With a remainder (float builds: the particle field "diffusion.remainder"), the
/// rounding error is carried instead of lost: delta + *remainder is added and *remainder keeps what the rounded
/// sum dropped (exact when |c| >= |delta + r|, Fast2Sum). In float, a particle at c = 0.25 cannot take a change
/// below half an ulp (1.5e-8) while its near-empty neighbour receives it in full, so over 1e5 sub-steps the
/// rounding created 2.2e-5 of the pigment (docs/validation.md, "Soak and stress"); with the remainder, the pigment
/// plus the remainders follows the exact update and the rounding no longer accumulates.
[[nodiscard]] inline real add_carried(real c, real delta, real* remainder) noexcept {
  if (remainder == nullptr) return flush_tiny(c + delta);
  const real b = delta + *remainder;
  const real sum = flush_tiny(c + b);
  *remainder = b - (sum - c);
  return sum;
}

/// Adds the particle field "diffusion.remainder" (one real per pigment) that add_carried() keeps, in float builds
/// with pigments; returns its handle, or particle_set::no_field (double builds need none: their drift was 1e-14).
inline std::size_t add_remainder_field(particle_set& f) {
  if constexpr (is_double_precision)
    return particle_set::no_field;
  else
    return f.pigment_count() > 0 ? f.add_field("diffusion.remainder", f.pigment_count()) : particle_set::no_field;
}

/// The remainders of add_remainder_field()'s handle, or an empty span for no_field (the update then rounds).
[[nodiscard]] inline std::span<real> remainder_values(particle_set& f, std::size_t handle) {
  return handle < f.added_field_count() ? f.field(handle) : std::span<real>{};
}

namespace detail {

/// One explicit Euler step dst_i = src_i + dt sum_j a_ij (src_i - src_j) for K pigments (particle-major).
/// KC is K known at compile time (the hot small cases) or 0 for a run-time K.
template <std::size_t KC>
void euler_step_k(const neighbor::neighbor_lists& nl, std::span<const real> a, std::span<const real> src, std::span<real> dst,
                  std::size_t k_count, real dt, std::span<real> remainder) {
  real* const rem = remainder.empty() ? nullptr : remainder.data();
  const std::size_t n = nl.queries();
  parallel_for_each(n, [&](std::size_t i) {
    const std::uint32_t p0 = nl.offsets[i], p1 = nl.offsets[i + 1];
    if constexpr (KC > 0) {
      real acc[KC] = {};
      const real* ci = src.data() + i * KC;
      for (std::uint32_t p = p0; p < p1; ++p) {
        const real w = a[p];
        const real* cj = src.data() + std::size_t{nl.indices[p]} * KC;
        for (std::size_t k = 0; k < KC; ++k) acc[k] += w * (ci[k] - cj[k]);
      }
      for (std::size_t k = 0; k < KC; ++k) dst[i * KC + k] = add_carried(ci[k], dt * acc[k], rem ? rem + i * KC + k : nullptr);
    } else {
      for (std::size_t k = 0; k < k_count; ++k) {
        const real ci = src[i * k_count + k];
        real acc = 0;
        for (std::uint32_t p = p0; p < p1; ++p) acc += a[p] * (ci - src[std::size_t{nl.indices[p]} * k_count + k]);
        dst[i * k_count + k] = add_carried(ci, dt * acc, rem ? rem + i * k_count + k : nullptr);
      }
    }
  });
}

}  // namespace detail

/// One explicit Euler step of dc_i/dt = sum_j a_ij (c_i - c_j) for every pigment, with a_ij = b_ij D_ij (1/s)
/// per entry of nl; reads src, writes dst (both size n * k_count, particle-major; they must not alias). A non-empty
/// `remainder` (n * k_count) carries each entry's rounding error to the next step (add_carried).
inline void euler_step(const neighbor::neighbor_lists& nl, std::span<const real> a, std::span<const real> src, std::span<real> dst,
                       std::size_t k_count, real dt, std::span<real> remainder = {}) {
  switch (k_count) {
    case 1:
      detail::euler_step_k<1>(nl, a, src, dst, 1, dt, remainder);
      break;
    case 2:
      detail::euler_step_k<2>(nl, a, src, dst, 2, dt, remainder);
      break;
    case 3:
      detail::euler_step_k<3>(nl, a, src, dst, 3, dt, remainder);
      break;
    case 4:
      detail::euler_step_k<4>(nl, a, src, dst, 4, dt, remainder);
      break;
    case 8:
      detail::euler_step_k<8>(nl, a, src, dst, 8, dt, remainder);
      break;
    default:
      detail::euler_step_k<0>(nl, a, src, dst, k_count, dt, remainder);
      break;
  }
}

}  // namespace diffusion

PAINTSPH_NAMESPACE_END
