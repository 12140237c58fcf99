#pragma once
/// @file
/// pressure::dfsph: divergence-free SPH (Bender & Koschier 2015, 2017) as one pressure policy.
///
/// Each sub-step, at the fresh positions and densities:
///  1. the factor alpha_i = rho_i / D_i, D_i = (G_i^f + w G_i^b) . (G_i^f + G_i^b) + m_i sum_j m_j |grad W_ij|^2,
///     G_i^f = sum_j m_j grad W_ij (fluid), G_i^b = sum_b rho0_i V_b grad W_ib (Akinci walls), w = wall_factor:
///     the diagonal of the linearised density-rate equations, so kappa_i = alpha_i * residual / dt^k;
///  2. the divergence-free solve on the current velocities (the paper's end-of-step solve, done here where
///     the neighbours and densities are fresh): Jacobi on the stiffness kappa^v until the mean (and the max, if
///     max_divergence_tolerance < 1) compressing divergence max(0, D rho / Dt) * dt / rho0 is under its tolerance;
///  3. the constant-density solve on v* = v + dv_div + dt a (a: gravity, viscosity, elasticity): Jacobi on
///     kappa until the predicted compression max(0, rho* - rho0) / rho0 has mean <= `tolerance` and max <=
///     `max_tolerance`, rho* = rho0 + beta (rho - rho0) + dt D rho / Dt (v*);
///  4. ctx.acceleration += (dv_div + dv_density) / dt, and ctx.fluid.pressures() = (kappa + kappa^v) rho, Pa (at
///     dt < tau only the warm-started part of kappa counts in full; see below).
///
/// The velocity change of a stiffness field kappa (m^2/s^2) is
///   dv_i = -dt [ sum_j m_j (kappa_i / rho_i + kappa_j / rho_j) grad W_ij + w sum_b rho0_i V_b (kappa_i / rho_i) grad W_ib ],
/// the symmetric pressure acceleration of pressure_force.hpp with p = kappa rho. w = 1 is Akinci's wall (as in
/// Bender & Koschier's SPlisHSPlasH); w = 2 would mirror the pressure into the wall as pcisph and wcsph do, but
/// it makes the system unsymmetric and the Jacobi iteration lost the resting column (rms speed 0.37 m/s, against
/// 0.15 at w = 1). With w = 1 the wall layer carries about twice the hydrostatic pressure.
///
/// Both solves are projected Jacobi iterations, kappa_i <- max(0, kappa_i + omega alpha_i r_i / dt^k) on the signed
/// residual r_i, so a stiffness carried over by the warm start that pushes too hard is taken back and the free
/// surface (under-dense, r < 0) never pulls. omega = 0.5 by default: at 1 the iteration diverged on the resting
/// column (the error grew 15% per iteration). The stopping tests measure the complementarity residual: the
/// compression still to remove, plus the push of a positive stiffness where the fluid already expands (without
/// it a warm start that pushes too hard is accepted at once and pumps energy into a resting column).
/// Both are warm-started from the previous sub-step's stiffness, matched by particle id (particles are
/// reordered and removed between sub-steps). Both stiffnesses are carried over as pressures (m^2/s^2), so the
/// velocity change of the warm start scales with the new dt: re-applying the previous divergence impulse
/// kappa^v dt_prev instead (as SPlisHSPlasH does) kicked the fluid at every short sub-step after a long one (a
/// resting column at dt = 1e-6 s reached 500 kPa).
///
/// Short sub-steps. kappa grows as 1 / dt^2: forcing an existing density error e = rho - rho0 out within a
/// 1e-6 s sub-step would move particles at e h / dt. The existing error is therefore weighted by
/// beta = (dt / tau)^2, tau = max(dt, settings.min_correction_time, step_context::stable_dt when the simulation
/// provides it): the stiffness it gets is the one a step tau would have given it, applied for dt. At dt >= tau
/// this is Bender & Koschier's solver; at dt << tau the pressure and the velocity change per step stay bounded
/// (the correction acts as a force, not as an impulse). The new compression the step itself would make (the
/// dt D rho / Dt term) is always removed in full. In the reported pressure, the stiffness a short step adds beyond
/// its warm start, and the divergence stiffness, count with dt / tau: they remove existing motion within dt (an
/// impulse, which grows as 1 / dt), while the warm-started stiffness (the hydrostatic part) counts in full. A resting
/// column at dt = 1e-6 s reported 1.1 MPa before this.
///
/// The reported max_error and mean_error are the predicted compression of the density solve with the full
/// existing error (beta = 1), so they equal the solver's residual at ordinary steps and honestly show an error
/// that a short step left partly in place.
///
/// Known limit: the Jacobi solve propagates pressure a few particle layers per iteration. A cold-started deep
/// column (80 layers at the default 4.5 ms step) falls onto the bottom before its pressure is built, is pushed
/// through the wall and blows up (tests/pressure/dfsph_test.cpp, hidden case).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "paintsph/core/parallel.hpp"
#include "paintsph/core/validate.hpp"
#include "paintsph/policies.hpp"
#include "paintsph/pressure/pcisph.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace pressure {

/// DFSPH pressure solver (divergence-free solve, then constant-density solve; see the file comment).
class dfsph {
 public:
  static constexpr bool enabled = true;            ///< always runs
  static constexpr bool constraint_solver = true;  ///< its acceleration holds the density at the chosen dt (not a force)

  /// Settings.
  struct settings_type {
    /// Density solve: stop when the mean predicted compression max(0, rho* - rho0) / rho0 is <= this, in [1e-6, 0.5].
    real tolerance = real(0.001);
    /// Density solve: and when the largest predicted compression of any particle is <= this, in [tolerance, 1]. The
    /// mean alone is diluted by the many particles of a quiet bulk and the under-dense free surface: a splash or an
    /// impact can compress a few particles by several per cent while the mean stays under 0.1%. 1% is the local
    /// compression the validations accept (the hydrostatic column's max compression <= 1%).
    real max_tolerance = real(0.01);
    std::size_t min_iterations = 2;    ///< density solve: at least this many corrections, in [0, max_iterations]
    std::size_t max_iterations = 100;  ///< density solve cap; the step flags pressure_not_converged when reached, in [1, 10000]
    /// Divergence solve: stop when the mean compressing divergence max(0, D rho / Dt) * dt / rho0 is <= this
    /// (the compression that divergence would cause within the sub-step), in [1e-6, 0.5].
    real divergence_tolerance = real(0.001);
    /// Divergence solve: and when the largest compressing divergence of any particle, in the same units, is <= this,
    /// in [divergence_tolerance, 1].
    real max_divergence_tolerance = 1;
    std::size_t min_divergence_iterations = 1;    ///< divergence solve: at least this many, in [0, max_divergence_iterations]
    std::size_t max_divergence_iterations = 100;  ///< divergence solve cap (reaching it is not flagged), in [0, 10000]; 0 skips it
    /// Shortest time over which an existing density error is removed, s, in [0, 1]: at a sub-step dt below it the
    /// existing error is weighted by (dt / min_correction_time)^2 (see the file comment). 0.2 ms is shorter than the
    /// steps of the validated scenes (1.6 to 4.5 ms at 1 cm), so they run Bender & Koschier's solver unchanged,
    /// and bounds the correction speed at a 1e-6 s step to what a 0.2 ms step would give (a few cm/s per 0.1% of
    /// compression at h = 2 cm, instead of metres per second). 0 turns the weighting off.
    real min_correction_time = real(2e-4);
    bool warm_start = true;      ///< start both solves from the previous sub-step's stiffness (by particle id)
    real warm_start_factor = 1;  ///< share of the previous stiffness the warm start applies, in [0, 1]
    /// omega in kappa += omega alpha r / dt^k, in (0, 1]. 1 is Bender & Koschier's update, which diverged in the
    /// projected form on the resting column (see the file comment).
    real relaxation = real(0.5);
    /// w: how much of the particle's own stiffness the wall pushes back with, in [1, 2]. 1 is Akinci et al. 2012;
    /// 2 mirrors the pressure into the wall (p_b = p_i, rho_b = rho0) as pressure_force.hpp does for pcisph and wcsph.
    real wall_factor = 1;

    /// Throws config_error when out of range.
    void validate() const {
      validate::in_range("dfsph.tolerance", tolerance, real(1e-6), real(0.5));
      validate::in_range("dfsph.max_tolerance", max_tolerance, tolerance, real(1));
      validate::in_range("dfsph.max_iterations", max_iterations, std::size_t{1}, std::size_t{10000});
      validate::in_range("dfsph.min_iterations", min_iterations, std::size_t{0}, max_iterations);
      validate::in_range("dfsph.divergence_tolerance", divergence_tolerance, real(1e-6), real(0.5));
      validate::in_range("dfsph.max_divergence_tolerance", max_divergence_tolerance, divergence_tolerance, real(1));
      validate::in_range("dfsph.max_divergence_iterations", max_divergence_iterations, std::size_t{0}, std::size_t{10000});
      validate::in_range("dfsph.min_divergence_iterations", min_divergence_iterations, std::size_t{0}, max_divergence_iterations);
      validate::in_range("dfsph.warm_start_factor", warm_start_factor, real(0), real(1));
      validate::in_range("dfsph.min_correction_time", min_correction_time, real(0), real(1));
      validate::in_range("dfsph.relaxation", relaxation, real(1e-3), real(1));
      validate::in_range("dfsph.wall_factor", wall_factor, real(1), real(2));
    }
  };
  settings_type settings;  ///< settings

  /// Counts over all solve() calls since construction or reset_statistics() (the step report has only the sum).
  struct statistics {
    std::size_t solves = 0;                      ///< solve() calls with at least one particle
    std::size_t divergence_iterations = 0;       ///< divergence-solve corrections, summed
    std::size_t density_iterations = 0;          ///< density-solve corrections, summed
    std::size_t density_not_converged = 0;       ///< density solves that stopped at max_iterations
    std::size_t divergence_capped = 0;           ///< divergence solves that stopped at max_divergence_iterations
    std::size_t last_divergence_iterations = 0;  ///< of the last solve
    std::size_t last_density_iterations = 0;     ///< of the last solve
    real last_beta = 1;                          ///< weight (dt / tau)^2 of the existing density error in the last solve
  };
  /// Counts of the solves so far.
  [[nodiscard]] const statistics& stats() const noexcept { return stats_; }
  /// Zeroes the counts.
  void reset_statistics() noexcept { stats_ = {}; }

  /// Runs both solves and adds the pressure acceleration to ctx.acceleration; fills ctx.fluid.pressures() (Pa).
  template <class Ctx>
  pressure_result solve(Ctx& ctx) {
    auto& f = ctx.fluid;
    const std::size_t n = f.size();
    pressure_result res;
    if (n == 0) return res;
    const real grad_sum = grad_sum_.get(ctx.kernel, ctx.spacing);
    const real dt = ctx.dt;
    const auto x = f.positions();
    const auto v = f.velocities();
    const auto m = f.masses();
    const auto rho = f.densities();
    const auto ids = f.ids();
    const auto& b = ctx.boundary;
    const real wf = settings.wall_factor;
    const real omega = settings.relaxation;
    alpha_.resize(n);
    kappa_.resize(n);
    kappav_.resize(n);
    dk_.resize(n);
    vw_.resize(n);
    dvp_.resize(n);

    // 1. alpha_i from the current positions.
    parallel_for_each(n, [&](std::size_t i) {
      vec3 gf = vec3::Zero(), gb = vec3::Zero();
      real sq = 0;
      for (const std::uint32_t j : ctx.fluid_neighbors.of(i)) {
        const vec3 g = ctx.kernel.gradient(ctx.separation(x[i], x[j]));
        gf += m[j] * g;
        sq += m[j] * g.squaredNorm();
      }
      const real r0 = ctx.rest_density(i);
      for (const std::uint32_t k : ctx.boundary_neighbors.of(i))
        gb += r0 * b.volumes[k] * ctx.kernel.gradient(ctx.separation(x[i], b.positions[k]));
      // The sum term is positive and dominates; the product can dip below zero only for odd wall geometries.
      const real own = m[i] * sq;
      const real d = std::max((gf + wf * gb).dot(gf + gb) + own, real(0.5) * own);
      alpha_[i] = d > real(1e-6) * m[i] * m[i] * grad_sum ? rho[i] / d : real(0);
    });

    // The velocity change of the stiffness increments dk_ (m^2/s^2), added to vw_ and dvp_; kappa_ += dk_.
    auto apply = [&] {
      parallel_for_each(n, [&](std::size_t i) {
        const real ki = dk_[i] / rho[i];
        vec3 s = vec3::Zero();
        for (const std::uint32_t j : ctx.fluid_neighbors.of(i))
          s += m[j] * (ki + dk_[j] / rho[j]) * ctx.kernel.gradient(ctx.separation(x[i], x[j]));
        const real r0 = ctx.rest_density(i);
        for (const std::uint32_t k : ctx.boundary_neighbors.of(i))
          s += wf * r0 * b.volumes[k] * ki * ctx.kernel.gradient(ctx.separation(x[i], b.positions[k]));
        const vec3 dv = -dt * s;
        vw_[i] += dv;
        dvp_[i] += dv;
        kappa_[i] += dk_[i];
      });
    };
    // D rho_i / Dt of the working velocities vw_, kg/(m^3 s).
    auto density_rate = [&](std::size_t i) {
      real d = 0;
      for (const std::uint32_t j : ctx.fluid_neighbors.of(i))
        d += m[j] * (vw_[i] - vw_[j]).dot(ctx.kernel.gradient(ctx.separation(x[i], x[j])));
      const real r0 = ctx.rest_density(i);
      for (const std::uint32_t k : ctx.boundary_neighbors.of(i))
        d += r0 * b.volumes[k] * (vw_[i] - b.velocities[k]).dot(ctx.kernel.gradient(ctx.separation(x[i], b.positions[k])));
      return d;
    };
    // Warm start: dk_ = the stored stiffness (scaled by `scale`), kappa_ = 0, then one apply().
    auto warm = [&](const std::vector<real>& by_id, real scale) {
      std::fill(kappa_.begin(), kappa_.end(), real(0));
      if (!settings.warm_start) return false;
      const bool any = parallel_reduce_each(
          n, false,
          [&](std::size_t i) {
            const std::size_t id = ids[i];
            const real k = id < by_id.size() ? by_id[id] * scale : real(0);
            dk_[i] = std::isfinite(k) && k > 0 ? k : real(0);
            return dk_[i] > 0;
          },
          [](bool a, bool c) { return a || c; });
      if (any) apply();
      return any;
    };
    auto store = [&](std::vector<real>& by_id, real scale) {
      const std::size_t top = static_cast<std::size_t>(*std::max_element(ids.begin(), ids.end())) + 1;
      if (by_id.size() < top) by_id.resize(top, real(0));
      parallel_for_each(n, [&](std::size_t i) { by_id[ids[i]] = kappa_[i] * scale; });
    };

    struct error_sums {
      real max = 0, sum = 0, max_full = 0, sum_full = 0;
    };
    const auto combine = [](error_sums a, error_sums c) {
      return error_sums{std::max(a.max, c.max), a.sum + c.sum, std::max(a.max_full, c.max_full), a.sum_full + c.sum_full};
    };
    const real inv_n = real(1) / static_cast<real>(n);

    const real tau = std::max(dt, reference_step(ctx));
    const real beta = (dt / tau) * (dt / tau);
    // At dt < tau the stiffness a step adds beyond its warm start, and the divergence stiffness, are impulses that
    // remove existing motion within dt; as pressures (and for the next warm start) they count with dt / tau.
    const real share = dt / tau;

    // 2. Divergence-free solve on the current velocities.
    std::copy(v.begin(), v.end(), vw_.begin());
    std::fill(dvp_.begin(), dvp_.end(), vec3::Zero());
    std::size_t div_it = 0;
    if (settings.max_divergence_iterations > 0) {
      warm(kappav_by_id_, settings.warm_start_factor);
      for (;;) {
        // The residual and the speculative increment (applied only if the loop goes on).
        const error_sums s = parallel_reduce_each(
            n, error_sums{},
            [&](std::size_t i) {
              const real d = density_rate(i);
              dk_[i] = std::max(real(0), kappa_[i] + omega * alpha_[i] * d / dt) - kappa_[i];
              // Complementarity residual: compression still to remove, or stiffness pushing where the fluid
              // already expands (what the projected update would take back), as a relative density change.
              const real c =
                  (alpha_[i] > 0 ? std::abs(dk_[i]) * dt / (omega * alpha_[i]) : std::max(real(0), d)) * dt / ctx.rest_density(i);
              return error_sums{c, c, 0, 0};
            },
            combine);
        if (div_it >= settings.min_divergence_iterations && s.sum * inv_n <= settings.divergence_tolerance &&
            s.max <= settings.max_divergence_tolerance)
          break;
        if (div_it >= settings.max_divergence_iterations) {
          ++stats_.divergence_capped;
          break;
        }
        apply();
        ++div_it;
      }
      store(kappav_by_id_, share);
      std::swap(kappa_, kappav_);
    } else {
      kappav_.assign(n, real(0));
    }

    // 3. Constant-density solve on v* = v + dv_div + dt a.
    parallel_for_each(n, [&](std::size_t i) { vw_[i] += dt * ctx.acceleration[i]; });
    warm(kappa_by_id_, settings.warm_start_factor);
    kw_.assign(kappa_.begin(), kappa_.end());
    std::size_t it = 0;
    const real inv_dt2 = real(1) / (dt * dt);
    for (;;) {
      const error_sums s = parallel_reduce_each(
          n, error_sums{},
          [&](std::size_t i) {
            const real r0 = ctx.rest_density(i);
            const real step = dt * density_rate(i);
            const real e = rho[i] - r0;
            const real r = beta * e + step;  // predicted density error of the solve's target, kg/m^3
            dk_[i] = std::max(real(0), kappa_[i] + omega * alpha_[i] * r * inv_dt2) - kappa_[i];
            const real c = (alpha_[i] > 0 ? std::abs(dk_[i]) * dt * dt / (omega * alpha_[i]) : std::max(real(0), r)) / r0;
            const real full = std::max(real(0), e + step) / r0;
            return error_sums{c, c, full, full};
          },
          combine);
      res.max_error = s.max_full;
      res.mean_error = s.sum_full * inv_n;
      if (it >= settings.min_iterations && s.sum * inv_n <= settings.tolerance && s.max <= settings.max_tolerance) break;
      if (it >= settings.max_iterations) {
        res.converged = false;
        ++stats_.density_not_converged;
        break;
      }
      apply();
      ++it;
    }

    // 4. Pressure acceleration and the pressure field.
    const auto p = f.pressures();
    const real inv_dt = real(1) / dt;
    parallel_for_each(n, [&](std::size_t i) {
      ctx.acceleration[i] += dvp_[i] * inv_dt;
      kappa_[i] = kw_[i] + share * (kappa_[i] - kw_[i]);
      p[i] = (kappa_[i] + share * kappav_[i]) * rho[i];
    });
    store(kappa_by_id_, real(1));
    res.iterations = div_it + it;
    ++stats_.solves;
    stats_.divergence_iterations += div_it;
    stats_.density_iterations += it;
    stats_.last_divergence_iterations = div_it;
    stats_.last_density_iterations = it;
    stats_.last_beta = beta;
    return res;
  }

  /// No limit of its own (no_dt_limit): the simulation's CFL limit cfl * h / v_max (0.2 h / v with h = 2 spacings is
  /// the paper's 0.4 spacing / v) and its force limit on the non-pressure accelerations bound the step. A constraint
  /// solver needs no gravity limit: at rest the solve balances g at any dt.
  template <class Ctx>
  [[nodiscard]] real max_dt(const Ctx&) const noexcept {
    return no_dt_limit;
  }

 private:
  // The correction time tau of an existing density error, s: step_context::stable_dt when the simulation provides
  // it, and at least settings.min_correction_time.
  template <class Ctx>
  real reference_step(const Ctx& ctx) const {
    real t = settings.min_correction_time;
    if constexpr (requires { ctx.stable_dt; }) {
      if (ctx.stable_dt > t) t = static_cast<real>(ctx.stable_dt);
    }
    return t;
  }

  prototype_gradient_cache grad_sum_;
  std::vector<real> alpha_, kappa_, kappav_, kw_, dk_;
  std::vector<vec3> vw_, dvp_;
  std::vector<real> kappa_by_id_, kappav_by_id_;  // density and divergence stiffness by particle id, m^2/s^2
  statistics stats_;
};

static_assert(pressure_policy<dfsph>);

}  // namespace pressure

PAINTSPH_NAMESPACE_END
