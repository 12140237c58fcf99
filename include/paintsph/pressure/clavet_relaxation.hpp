#pragma once
/// @file
/// pressure::clavet_relaxation: double density relaxation of Clavet, Beaudoin & Poulin 2005
/// ("Particle-based viscoelastic fluid simulation"), written as a pressure-slot policy.
///
/// Why it fits the pressure slot. Clavet predicts x* = x + dt v (v already holding the gravity and
/// viscosity impulses), displaces x* by the relaxation D, and sets v_new = (x* + D - x) / dt. The
/// simulation integrates semi-implicitly, v_new = v + dt a, x_new = x + dt v_new. With the pressure
/// acceleration a_p = D / dt^2 added to a, v_new = v + dt a_other + D / dt and x_new = x + dt v + dt^2 a_other
/// + D: exactly Clavet's update. So solve() predicts x* = x + dt (v + dt a), relaxes it and adds D / dt^2.
///
/// The relaxation, with q = r_ij / h (h = ctx.kernel.support()) and only pairs with 0 < r_ij < h:
///   rho_i = sum_j (1 - q)^2, rho_near_i = sum_j (1 - q)^3          (dimensionless, self excluded)
///   P_i = k (rho_i - rho0),  P_near_i = k_near rho_near_i           (m/s^2)
///   D_i = - dt^2 sum_j [ Pbar_ij (1 - q) + Pbar_near_ij (1 - q)^2 ] r_hat_ij,  r_hat_ij = (x*_j - x*_i) / r_ij
/// with Pbar_ij = (P_i + P_j) / 2. This is Clavet's sequential loop (every ordered pair (i, j) moves i by
/// -D_ij/2 and j by +D_ij/2) summed in Jacobi (gather) form: each particle sums its own share of each
/// pair, so the loop is parallel, bitwise deterministic for any thread count, and conserves momentum
/// (the pair terms are antisymmetric). Jacobi rather than Gauss-Seidel means one iteration relaxes a
/// little less than Clavet's in-place loop; `iterations` > 1 repeats the relaxation from the displaced
/// positions (densities re-evaluated each time).
///
/// Boundary (wall, paper) particles within h add boundary_weight (1 - q)^2 and (1 - q)^3 to the
/// densities and push (or, under rest density, pull: adhesion) the fluid particle with its own P_i;
/// they do not move. Neighbour lists are those of the sub-step's start positions: pairs that come within
/// h only at x* are missed, pairs that leave h are skipped (q >= 1); at CFL-limited steps this is small.
///
/// Rest state. Inside a uniform fluid the pair terms cancel at any density, so the density of a resting
/// blob is set by its free surface, where the always-repulsive near pressure must be balanced by a
/// negative P: the interior settles at rho ~ rho0 (1 - c k_near / k) with c ~ 0.1 for h = 2 spacings
/// (measured: mean rho/rho0 = 0.69, 0.89, 0.95, 0.99 for k_near/k = 4, 1, 0.5, 0.2 in the resting-blob
/// test). The defaults (k_near / k = 0.5) keep a blob within ~5% of rho0; raise k_near for more
/// anti-clustering and surface tension, at the price of a lower resting density.
///
/// The dimensionless densities are kept by the policy (densities(), near_densities()): particle_set's
/// SPH densities (kg/m^3) are left untouched for the other policies. particle_set::pressures() receives
/// P_i + P_near_i (m/s^2, may be negative: it is Clavet's pseudo-pressure, not Pa).
///
/// Stability guards (each documented with the reason):
///  - pairs with q >= 1 or r < 1e-6 h are ignored: outside the support, resp. no direction (r_hat = 0/0);
///  - the relaxation displacement of a particle per iteration is capped at max_displacement * h: the
///    explicit relaxation overshoots when particles are badly overlapped (e.g. after a drag), and a
///    displacement beyond a fraction of h jumps over neighbours and injects energy;
///  - the speed after the step is capped at max_step * h / dt: a particle never moves more than
///    max_step * h per sub-step, which keeps the neighbour lists valid;
///  - max_dt() limits dt to dt_factor * sqrt(h / (k S2 + k_near S3)) (S2, S3 the lattice sums of
///    (1 - q)^2 and (1 - q)^3): the relaxation acts like a spring of stiffness ~ (k S2 + k_near S3) / h,
///    and a Jacobi step is stable only when dt^2 times that stays below ~1.
///  - a fluid particle closer than boundary_min_distance * spacing to a wall particle is pushed out to that
///    distance (Clavet resolves collisions with separate geometry; with particle walls the density terms
///    alone let a particle slip through the holes of the wall lattice, at s / sqrt(2) from four wall
///    particles, when gravity presses it on the wall);
/// The caps break exact momentum conservation only while they are active.

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "paintsph/core/parallel.hpp"
#include "paintsph/core/validate.hpp"
#include "paintsph/policies.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace pressure {

/// Sums of (1 - q)^p over a full cubic lattice neighbourhood of `spacing` (origin excluded, q = r / h),
/// for p = 1, 2, 3: the dimensionless Clavet densities of a particle inside a resting lattice.
struct clavet_lattice_sums {
  real s1 = 0;  ///< sum (1 - q)
  real s2 = 0;  ///< sum (1 - q)^2: the density of a lattice particle
  real s3 = 0;  ///< sum (1 - q)^3: the near density of a lattice particle
};

/// Computes clavet_lattice_sums for support h and lattice spacing s (both m, > 0).
[[nodiscard]] inline clavet_lattice_sums clavet_prototype_sums(real h, real s) {
  clavet_lattice_sums out;
  if (!(h > 0 && s > 0)) return out;
  const int n = static_cast<int>(std::ceil(h / s)) + 1;
  for (int z = -n; z <= n; ++z)
    for (int y = -n; y <= n; ++y)
      for (int x = -n; x <= n; ++x) {
        if (x == 0 && y == 0 && z == 0) continue;
        const real q = (vec3(real(x), real(y), real(z)) * s).norm() / h;
        if (q >= 1) continue;
        const real t = 1 - q;
        out.s1 += t;
        out.s2 += t * t;
        out.s3 += t * t * t;
      }
  return out;
}

/// Clavet double density relaxation (prediction-relaxation) in the pressure slot.
class clavet_relaxation {
 public:
  static constexpr bool enabled = true;  ///< always runs
  /// Settings. Densities are dimensionless sums; the stiffnesses turn them into accelerations.
  struct settings_type {
    real rest_density = 0;     ///< rho0, dimensionless, in [0, 1e4]; 0 = the lattice sum S2 at the scene spacing (a resting 3D lattice)
    real stiffness = 50;       ///< k, m/s^2 per unit density, in [0, 1e9]
    real near_stiffness = 25;  ///< k_near, m/s^2 per unit near density, in [0, 1e9] (see "Rest state" above for the ratio to k)
    real boundary_weight = 1;  ///< scale of wall/paper particles in the densities, dimensionless, in [0, 10]
    real boundary_min_distance =
        real(0.8);  ///< fluid particles are pushed out to this distance from wall particles, fraction of the spacing, in [0, 2]; 0 = off
    std::size_t iterations = 1;          ///< relaxation passes per sub-step, in [1, 100]
    real max_displacement = real(0.25);  ///< cap of one pass's displacement, fraction of h, in (0, 1]
    real max_step = real(0.5);           ///< cap of a particle's motion per sub-step (speed <= max_step h / dt), fraction of h, in (0, 10]
    real dt_factor = real(0.5);          ///< factor of the stability limit in max_dt(), in (0, 10]
    /// Throws config_error when out of range.
    void validate() const {
      validate::in_range("clavet_relaxation.rest_density", rest_density, real(0), real(1e4));
      validate::in_range("clavet_relaxation.stiffness", stiffness, real(0), real(1e9));
      validate::in_range("clavet_relaxation.near_stiffness", near_stiffness, real(0), real(1e9));
      validate::in_range("clavet_relaxation.boundary_weight", boundary_weight, real(0), real(10));
      validate::in_range("clavet_relaxation.boundary_min_distance", boundary_min_distance, real(0), real(2));
      validate::in_range("clavet_relaxation.iterations", iterations, std::size_t{1}, std::size_t{100});
      validate::in_range("clavet_relaxation.max_displacement", max_displacement, real(1e-4), real(1));
      validate::in_range("clavet_relaxation.max_step", max_step, real(1e-4), real(10));
      validate::in_range("clavet_relaxation.dt_factor", dt_factor, real(1e-4), real(10));
    }
  };
  settings_type settings;  ///< settings

  /// Relaxes the predicted positions and adds D / dt^2 to ctx.acceleration.
  template <class Ctx>
  pressure_result solve(Ctx& ctx) {
    auto& f = ctx.fluid;
    const std::size_t n = f.size();
    pressure_result res;
    res.iterations = 0;
    if (n == 0 || !(ctx.dt > 0)) return res;
    const real h = ctx.kernel.support();
    const real dt = ctx.dt;
    const real dt2 = dt * dt;
    const real rho0 = rest_density(h, ctx.spacing);
    const real k = settings.stiffness, kn = settings.near_stiffness, wb = settings.boundary_weight;
    const real r_min2 = real(1e-12) * h * h;
    const real inv_h = real(1) / h;
    const real h2 = h * h;
    const real max_d = settings.max_displacement * h;
    const real r_wall = settings.boundary_min_distance * ctx.spacing;
    const auto x = f.positions();
    const auto v = f.velocities();
    const auto pr = f.pressures();
    const auto bx = std::span<const vec3>(ctx.boundary.positions);
    xp0_.resize(n);
    xp_.resize(n);
    d_.resize(n);
    rho_.resize(n);
    rho_near_.resize(n);
    p_.resize(n);
    p_near_.resize(n);
    parallel_for_each(n, [&](std::size_t i) { xp_[i] = xp0_[i] = x[i] + dt * (v[i] + dt * ctx.acceleration[i]); });

    auto densities_at_prediction = [&] {
      parallel_for_each(n, [&](std::size_t i) {
        real d = 0, dn = 0;
        for (const std::uint32_t j : ctx.fluid_neighbors.of(i)) {
          const real r2 = ctx.separation(xp_[j], xp_[i]).squaredNorm();
          if (r2 <= r_min2 || r2 >= h2) continue;
          const real q = std::sqrt(r2) * inv_h;
          const real t = 1 - q;
          d += t * t;
          dn += t * t * t;
        }
        if (wb > 0) {
          for (const std::uint32_t b : ctx.boundary_neighbors.of(i)) {
            const real r2 = ctx.separation(bx[b], xp_[i]).squaredNorm();
            if (r2 <= r_min2 || r2 >= h2) continue;
            const real q = std::sqrt(r2) * inv_h;
            const real t = 1 - q;
            d += wb * t * t;
            dn += wb * t * t * t;
          }
        }
        rho_[i] = d;
        rho_near_[i] = dn;
        p_[i] = k * (d - rho0);
        p_near_[i] = kn * dn;
      });
    };

    for (std::size_t it = 0; it < settings.iterations; ++it) {
      densities_at_prediction();
      parallel_for_each(n, [&](std::size_t i) {
        vec3 disp = vec3::Zero();
        for (const std::uint32_t j : ctx.fluid_neighbors.of(i)) {
          const vec3 rij = ctx.separation(xp_[j], xp_[i]);
          const real r2 = rij.squaredNorm();
          if (r2 <= r_min2 || r2 >= h2) continue;
          const real r = std::sqrt(r2);
          const real q = r * inv_h;
          const real t = 1 - q;
          const real mag = real(0.5) * ((p_[i] + p_[j]) * t + (p_near_[i] + p_near_[j]) * t * t);
          disp -= (dt2 * mag / r) * rij;
        }
        if (wb > 0 || r_wall > 0) {
          for (const std::uint32_t b : ctx.boundary_neighbors.of(i)) {
            const vec3 rib = ctx.separation(bx[b], xp_[i]);
            const real r2 = rib.squaredNorm();
            if (r2 <= r_min2 || r2 >= h2) continue;
            const real r = std::sqrt(r2);
            const real t = 1 - r * inv_h;
            real push = wb * dt2 * (p_[i] * t + p_near_[i] * t * t);
            if (r < r_wall) push += r_wall - r;  // the wall guard: out to r_wall
            disp -= (push / r) * rib;
          }
        }
        const real len2 = disp.squaredNorm();
        if (len2 > max_d * max_d) disp *= max_d / std::sqrt(len2);
        d_[i] = disp;
      });
      parallel_for_each(n, [&](std::size_t i) { xp_[i] += d_[i]; });
      ++res.iterations;
    }

    const real v_max = settings.max_step * h / dt;
    parallel_for_each(n, [&](std::size_t i) {
      vec3 a_p = (xp_[i] - xp0_[i]) / dt2;
      const vec3 v_new = v[i] + dt * (ctx.acceleration[i] + a_p);
      const real s2 = v_new.squaredNorm();
      if (s2 > v_max * v_max) a_p = (v_new * (v_max / std::sqrt(s2)) - v[i]) / dt - ctx.acceleration[i];
      ctx.acceleration[i] += a_p;
      pr[i] = p_[i] + p_near_[i];
    });
    const auto stats = parallel_reduce_each(
        n, error_stats{},
        [&](std::size_t i) {
          const real e = rho0 > 0 ? std::max(real(0), rho_[i] - rho0) / rho0 : real(0);
          return error_stats{e, e};
        },
        [](error_stats a, error_stats c) {
          return error_stats{std::max(a.max, c.max), a.sum + c.sum};
        });
    res.max_error = stats.max;
    res.mean_error = stats.sum / static_cast<real>(n);
    res.converged = true;
    return res;
  }

  /// dt_factor * sqrt(h / (k S2 + k_near S3)), s (no limit when both stiffnesses are 0).
  template <class Ctx>
  [[nodiscard]] real max_dt(const Ctx& ctx) const {
    const real h = ctx.kernel.support();
    const clavet_lattice_sums s = clavet_prototype_sums(h, ctx.spacing);
    const real stiff = settings.stiffness * s.s2 + settings.near_stiffness * s.s3;
    if (!(stiff > 0)) return no_dt_limit;
    return settings.dt_factor * std::sqrt(h / stiff);
  }

  /// The rest density in use: settings.rest_density, or the lattice sum S2 when that is 0; dimensionless.
  [[nodiscard]] real rest_density(real support, real spacing) const {
    if (settings.rest_density > 0) return settings.rest_density;
    if (support != cached_h_ || spacing != cached_s_) {
      cached_h_ = support;
      cached_s_ = spacing;
      cached_rho0_ = clavet_prototype_sums(support, spacing).s2;
    }
    return cached_rho0_;
  }

  /// Clavet densities sum (1 - q)^2 of the last sub-step's last relaxation pass (evaluated before that
  /// pass's displacement), per particle as ordered during that sub-step (dimensionless).
  [[nodiscard]] std::span<const real> densities() const noexcept { return rho_; }
  /// Clavet near densities sum (1 - q)^3 of the last sub-step, per particle (dimensionless).
  [[nodiscard]] std::span<const real> near_densities() const noexcept { return rho_near_; }

 private:
  struct error_stats {
    real max = 0, sum = 0;
  };
  mutable real cached_h_ = 0, cached_s_ = 0, cached_rho0_ = 0;
  std::vector<vec3> xp0_, xp_, d_;
  std::vector<real> rho_, rho_near_, p_, p_near_;
};

static_assert(pressure_policy<clavet_relaxation>);

}  // namespace pressure

PAINTSPH_NAMESPACE_END
