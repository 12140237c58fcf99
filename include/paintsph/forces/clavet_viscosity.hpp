#pragma once
/// @file
/// viscosity::clavet_impulses: the pairwise radial viscosity impulses of Clavet et al. 2005.
///
/// For a pair within the support h (q = r_ij / h < 1) approaching each other, u = (v_i - v_j) . r_hat_ij > 0
/// with r_hat_ij = (x_j - x_i) / r_ij, Clavet applies the impulse I = dt (1 - q) (sigma u + beta u^2) r_hat_ij,
/// v_i -= I / 2, v_j += I / 2. sigma (1/s) is the linear term (a viscous fluid); beta (1/m) the
/// quadratic one (it stops particles from interpenetrating at high speed; Clavet uses it alone for
/// water-like fluids). In the acceleration slot this is a_i = -sum_j (1 - q)(sigma u + beta u^2) r_hat_ij / 2:
/// gather form, each particle sums its own half of each pair, so it is parallel, deterministic, and
/// conserves momentum exactly (the pair terms are antisymmetric, u_ij = u_ji).
///
/// Walls and paper (optional): a boundary particle within h acts as a resting partner of weight
/// wall_friction that takes no impulse (the full impulse goes to the fluid particle): a sticky canvas.
///
/// Canvas drag (an addition, not in Clavet; wall_drag > 0): a fluid particle near wall particles has its
/// velocity pulled toward theirs at the rate wall_drag * sum_b (1 - q_ib^2) (1/s), capped at 1/dt, so wet
/// ink holds on a tilted canvas instead of sliding off (the radial impulses alone give almost no
/// tangential friction on a flat wall). It damps only; it does not conserve momentum (the wall absorbs it).
///
/// Stability guards: a pair's impulse is capped at u (the pair stops approaching, never bounces back:
/// Clavet's explicit impulse overshoots when dt (1 - q)(sigma + beta u) > 1); pairs with r < 1e-6 h have
/// no direction and are skipped. max_dt() keeps the summed linear damping rate sigma S1 / 2 (S1 = lattice
/// sum of (1 - q)) under dt_factor / dt.

#include <algorithm>
#include <cmath>
#include <span>

#include "paintsph/core/parallel.hpp"
#include "paintsph/core/validate.hpp"
#include "paintsph/policies.hpp"
#include "paintsph/pressure/clavet_relaxation.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace viscosity {

/// Clavet's linear and quadratic radial viscosity impulses.
class clavet_impulses {
 public:
  static constexpr bool enabled = true;  ///< always runs
  /// Settings.
  struct settings_type {
    real sigma = 20;         ///< linear viscosity, 1/s, in [0, 1e6]
    real beta = real(0.5);   ///< quadratic viscosity, 1/m, in [0, 1e6]
    real wall_friction = 0;  ///< weight of wall/paper particles as resting partners, dimensionless, in [0, 10]; 0 = no wall coupling
    real wall_drag =
        0;  ///< canvas drag rate (not in Clavet), 1/s, in [0, 1e6]: pulls the velocity toward the wall velocity, weighted by (1 - q^2)
    real dt_factor = 1;  ///< max_dt = dt_factor * 2 / (sigma S1), in (0, 10]
    /// Throws config_error when out of range.
    void validate() const {
      validate::in_range("clavet_impulses.sigma", sigma, real(0), real(1e6));
      validate::in_range("clavet_impulses.beta", beta, real(0), real(1e6));
      validate::in_range("clavet_impulses.wall_friction", wall_friction, real(0), real(10));
      validate::in_range("clavet_impulses.wall_drag", wall_drag, real(0), real(1e6));
      validate::in_range("clavet_impulses.dt_factor", dt_factor, real(1e-4), real(10));
    }
  };
  settings_type settings;  ///< settings

  /// Adds the impulses divided by dt to ctx.acceleration.
  template <class Ctx>
  void apply(Ctx& ctx) const {
    auto& f = ctx.fluid;
    const std::size_t n = f.size();
    if (n == 0 || !(ctx.dt > 0)) return;
    const auto x = f.positions();
    const auto v = f.velocities();
    const auto bx = std::span<const vec3>(ctx.boundary.positions);
    const auto bv = std::span<const vec3>(ctx.boundary.velocities);
    const real h = ctx.kernel.support();
    const real inv_h = real(1) / h;
    const real r_min2 = real(1e-12) * h * h;
    const real dt = ctx.dt;
    const real sigma = settings.sigma, beta = settings.beta, wall = settings.wall_friction, drag = settings.wall_drag;
    // Impulse magnitude of one pair (velocity, m/s), capped at u.
    auto impulse = [&](real q, real u) {
      const real i = dt * (1 - q) * (sigma * u + beta * u * u);
      return std::min(i, u);
    };
    const real h2 = h * h, inv_h2 = real(1) / h2;
    parallel_for_each(n, [&](std::size_t i) {
      vec3 dv = vec3::Zero();
      for (const std::uint32_t j : ctx.fluid_neighbors.of(i)) {
        const vec3 rij = ctx.separation(x[j], x[i]);
        const real r2 = rij.squaredNorm();
        const real ur = (v[i] - v[j]).dot(rij);  // u * r: the sign test needs no square root
        if (ur <= 0 || r2 <= r_min2 || r2 >= h2) continue;
        const real r = std::sqrt(r2);
        const real u = ur / r;
        dv -= (real(0.5) * impulse(r * inv_h, u) / r) * rij;
      }
      if (wall > 0 || drag > 0) {
        real wsum = 0;
        vec3 vb = vec3::Zero(), dw = vec3::Zero();
        for (const std::uint32_t b : ctx.boundary_neighbors.of(i)) {
          const vec3 rib = ctx.separation(bx[b], x[i]);
          const real r2 = rib.squaredNorm();
          if (r2 <= r_min2 || r2 >= h2) continue;
          const real w = 1 - r2 * inv_h2;  // drag weight 1 - q^2: no square root
          wsum += w;
          vb += w * bv[b];
          if (wall > 0) {
            const real ur = (v[i] - bv[b]).dot(rib);
            if (ur <= 0) continue;
            const real r = std::sqrt(r2);
            dw -= (wall * impulse(r * inv_h, ur / r) / r) * rib;
          }
        }
        dv += dw;
        if (drag > 0 && wsum > 0) {
          // Linear drag toward the boundary's velocity; the rate is capped at 1/dt so it never overshoots.
          const real rate = std::min(drag * wsum, real(1) / dt);
          dv -= (rate * dt) * (v[i] + dv - vb / wsum);
        }
      }
      ctx.acceleration[i] += dv / dt;
    });
  }

  /// dt_factor * 2 / (sigma S1), s; no limit when sigma = 0.
  template <class Ctx>
  [[nodiscard]] real max_dt(const Ctx& ctx) const {
    if (!(settings.sigma > 0)) return no_dt_limit;
    const real s1 = pressure::clavet_prototype_sums(ctx.kernel.support(), ctx.spacing).s1;
    if (!(s1 > 0)) return no_dt_limit;
    return settings.dt_factor * real(2) / (settings.sigma * s1);
  }
};

static_assert(step_policy<clavet_impulses>);

}  // namespace viscosity

PAINTSPH_NAMESPACE_END
