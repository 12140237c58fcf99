#pragma once
/// @file
/// pressure::dfsph: divergence-free SPH (Bender & Koschier 2015, 2017) as one pressure policy.
///
/// Each sub-step, at the fresh positions and densities:
///  1. the factor alpha_i = rho_i / D_i, D_i = (G_i^f + G_i^w) . (G_i^f + G_i^b) + m_i sum_j m_j |grad W_ij|^2,
///     G_i^f = sum_j m_j grad W_ij (fluid), G_i^b = sum_b rho0_i V_b grad W_ib, and G_i^w the wall part of the
///     velocity change of kappa_i (below): the diagonal of the linearised density-rate equations, so
///     kappa_i = alpha_i * residual / dt^k;
///  2. the divergence-free solve on the current velocities (the paper's end-of-step solve, done here where
///     the neighbours and densities are fresh): Jacobi on the stiffness kappa^v until the mean (and the max, if
///     max_divergence_tolerance < 1) compressing divergence max(0, D rho / Dt) * dt / rho0 is under its tolerance;
///  3. the constant-density solve on v* = v + dv_div + dt a (a: gravity, viscosity, elasticity): Jacobi on
///     kappa until the predicted compression max(0, rho* - rho0) / rho0 has mean <= `tolerance` and max <=
///     `max_tolerance`, rho* = rho0 + beta (rho - rho0) + dt D rho / Dt (v*);
///  4. ctx.acceleration += (dv_div + dv_density) / dt, and ctx.fluid.pressures() = (kappa + kappa^v) rho, Pa (at
///     dt < tau only the warm-started part of kappa counts in full; see below).
///
/// The velocity change of a stiffness field kappa (m^2/s^2, pressure / density) is the symmetric pressure
/// acceleration of pressure_force.hpp with p = kappa rho, times dt:
///   dv_i = -dt [ sum_j m_j (kappa_i / rho_i + kappa_j / rho_j) grad W_ij + sum_b V_b (rho0_i kappa_i / rho_i + p_b / rho0_i) grad W_ib ].
/// The wall pressure p_b (Pa) depends on `wall` (the density solve) and `divergence_wall` (the divergence solve):
///  - wall_model::extrapolated (default, both): p_b is extrapolated from the fluid next to the wall (Adami, Hu &
///    Adams 2012; wall_pressure.hpp) from p_f = kappa_f rho_f, with the hydrostatic rise g . sum rho_f (x_b - x_f)
///    W / sum W in the density solve and without it in the divergence solve (kappa^v removes motion; it has no
///    hydrostatic part). p_b is recomputed after every Jacobi correction and its change is applied with the
///    correction. It enters D_i through G_i^w = G_i^b + sum_b rho0_i V_b (rho_i^2 W_ib / (rho0_i^2 sum_f W_bf)) grad W_ib
///    (p_b rises with kappa_i by rho_i W_ib / sum_f W_bf); the route through p_b to the neighbours' velocities is
///    left out of the diagonal, as the fluid neighbours' cross terms are. This is the wall that holds deep columns:
///    40 layers resting for 1 s went from 5 particles out of the tank and a 29% time-averaged pressure RMS error
///    (Akinci walls) to 0 out and 2.5% (bench/sweeps/column_depth_sweep).
///  - wall_model::akinci: p_b = 0, the single term rho0_i V_b kappa_i / rho_i grad W of Akinci et al. 2012 (Bender &
///    Koschier's SPlisHSPlasH), G_i^w = G_i^b. The wall layer carries about twice the hydrostatic pressure and
///    particles crowd into the wall.
///  - wall_model::mirrored: p_b = p_i rho0_i^2 / rho_i^2 (the wall mirrors the particle's own pressure),
///    G_i^w = 2 G_i^b. Not a pair force: it makes the system unsymmetric, and the Jacobi iteration lost the
///    resting column (rms speed 0.37 m/s, against 0.15 with Akinci walls).
///
/// Both solves are projected Jacobi iterations, kappa_i <- max(0, kappa_i + omega alpha_i r_i / dt^k) on the signed
/// residual r_i, so a stiffness carried over by the warm start that pushes too hard is taken back and the free
/// surface (under-dense, r < 0) never pulls. omega = 0.5 by default: at 1 the iteration diverged on the resting
/// column (the error grew 15% per iteration), and with extrapolated walls at 0.75 the 20-layer column did not get
/// through 1 s in 9 CPU-minutes (10 s at 0.5). The stopping tests measure the complementarity residual: the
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
/// Known limits. The Jacobi solve propagates pressure a few particle layers per iteration, so the density solve
/// of a deep column needs many iterations whenever its pressure must change as a whole: in the cold start (a
/// 40-layer column at 3.3 ms steps capped its density solve at 100 iterations in sub-steps 3 to 7, predicted
/// compression up to 16%), and in the column's slow breathing afterwards (10 to 70 iterations per sub-step, the
/// mean compression swinging between 0 and the 0.1% tolerance). Deeper, it loses the column: 80 layers (8,000
/// particles) capped the density solve in the second 10 ms frame and blew up in the third (predicted compression
/// 540%, 4,667 particles above the tank at 0.3 s; column_depth_sweep --layers 80 --seconds 0.3 --verbose), and 80
/// layers 5 particles wide broke up too (116 of 120 frames flagged in 3 s; tests/pressure/dfsph_test.cpp, hidden case). With max_iterations
/// = 1000 that column's first capped solves grew the predicted compression to 820% instead: run that long, the projected Jacobi iteration
/// (omega 0.5, the diagonal above) is not convergent on it. Measured in docs/validation.md ("Deep columns", eleventh session): the first
/// solves accept the column's free fall (its compression is only at the floor, under max_tolerance), and the one after has to build
/// the 80-layer pressure at once, which takes Jacobi about 790-870 corrections; in the 10 x 10 column (and at 40 layers with the cap at
/// 1,000) a solve that long grows a smooth mode by 0.2-0.55% per correction (80 layers: mean kappa 11 -> 93 in 1,000), which the exact
/// diagonal does not remove and Akinci walls do not show: the extrapolated wall's coupling, not the diagonal or the relaxation. The
/// sub-step's pressure also jitters: one sub-step's pressure RMS error was 20-37% of rho0 g H in resting 20- and 40-layer columns,
/// against 2-3% averaged over 1 s.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "paintsph/core/parallel.hpp"
#include "paintsph/core/validate.hpp"
#include "paintsph/policies.hpp"
#include "paintsph/pressure/pcisph.hpp"
#include "paintsph/pressure/wall_pressure.hpp"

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
    /// The density solve's wall pressure (see the file comment): extrapolated from the fluid with the hydrostatic
    /// rise (default), akinci (p_b = 0) or mirrored (p_b = p_i).
    wall_model wall = wall_model::extrapolated;
    /// The divergence solve's wall pressure: extrapolated (default; without the hydrostatic rise), akinci or
    /// mirrored. Akinci's term here let 4 particles out of a 40-layer column within 0.5 s; extrapolated kept all in.
    wall_model divergence_wall = wall_model::extrapolated;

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

    /// Lists the members for save_state() (the struct has padding, which is not saved).
    template <class Archive>
    void state(Archive& a) {
      a(solves, divergence_iterations, density_iterations, density_not_converged, divergence_capped, last_divergence_iterations,
        last_density_iterations, last_beta);
    }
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
    const std::size_t nb = b.size();
    const real omega = settings.relaxation;
    const wall_model wd = settings.wall, wv = settings.divergence_wall;
    alpha_.resize(n);
    alphav_.resize(n);
    kappa_.resize(n);
    kappav_.resize(n);
    dk_.resize(n);
    vw_.resize(n);
    dvp_.resize(n);

    // Extrapolated walls (one set of wall -> fluid lists for both solves: the density solve's pressure has the
    // hydrostatic rise, the divergence solve's not), and their sum_f W_bf for the diagonal.
    const bool any_extrapolated = wd == wall_model::extrapolated || wv == wall_model::extrapolated;
    if (any_extrapolated) {
      walls_.prepare(ctx);
      pk_.resize(n);
    }
    const std::span<const real> wsum = any_extrapolated ? walls_.weight_sums() : std::span<const real>{};

    // 1. alpha_i from the current positions, for each solve's wall model.
    parallel_for_each(n, [&](std::size_t i) {
      vec3 gf = vec3::Zero(), gb = vec3::Zero(), gx = vec3::Zero();
      real sq = 0;
      for (const std::uint32_t j : ctx.fluid_neighbors.of(i)) {
        const vec3 g = ctx.kernel.gradient(ctx.separation(x[i], x[j]));
        gf += m[j] * g;
        sq += m[j] * g.squaredNorm();
      }
      const real r0 = ctx.rest_density(i);
      const real q = rho[i] * rho[i] / (r0 * r0);
      for (const std::uint32_t k : ctx.boundary_neighbors.of(i)) {
        const vec3 d = ctx.separation(x[i], b.positions[k]);
        const vec3 g = r0 * b.volumes[k] * ctx.kernel.gradient(d);
        gb += g;
        // An extrapolated wall's stiffness rises with kappa_i by rho_i W_ib / (rho0_i sum_f W_bf) (in kappa units).
        if (any_extrapolated && wsum[k] > 0) gx += (q * ctx.kernel.value(d.norm()) / wsum[k]) * g;
      }
      // The velocity change of kappa_i dotted with the density rate's gradient (gf + gb), plus the neighbours'
      // own term. The sum term is positive and dominates; the product can dip below zero only for odd wall geometries.
      const real own = m[i] * sq;
      auto factor = [&](wall_model w) {
        const vec3 gv = w == wall_model::mirrored       ? vec3(gf + real(2) * gb)
                        : w == wall_model::extrapolated ? vec3(gf + gb + gx)
                                                        : vec3(gf + gb);
        const real d = std::max(gv.dot(gf + gb) + own, real(0.5) * own);
        return d > real(1e-6) * m[i] * m[i] * grad_sum ? rho[i] / d : real(0);
      };
      alpha_[i] = factor(wd);
      alphav_[i] = wv == wd ? alpha_[i] : factor(wv);
    });

    // The velocity change of the stiffness increments dk_ (m^2/s^2), added to vw_ and dvp_; kappa_ += dk_. With an
    // extrapolated wall (ex) the wall pressures are recomputed from kappa_ + dk_ and their change is applied too.
    auto apply = [&](wall_model w, bool hydrostatic) {
      const bool extrapolated = w == wall_model::extrapolated;
      if (extrapolated) {
        parallel_for_each(n, [&](std::size_t i) { pk_[i] = (kappa_[i] + dk_[i]) * rho[i]; });
        walls_.update(pk_, hydrostatic);
      }
      const std::span<const real> pw = extrapolated ? walls_.pressures() : std::span<const real>{};
      const real wf = w == wall_model::mirrored ? real(2) : real(1);
      parallel_for_each(n, [&](std::size_t i) {
        const real ki = dk_[i] / rho[i];
        vec3 s = vec3::Zero();
        for (const std::uint32_t j : ctx.fluid_neighbors.of(i))
          s += m[j] * (ki + dk_[j] / rho[j]) * ctx.kernel.gradient(ctx.separation(x[i], x[j]));
        const real r0 = ctx.rest_density(i);
        if (extrapolated) {
          const real inv_r0 = real(1) / r0;
          for (const std::uint32_t k : ctx.boundary_neighbors.of(i))
            s += b.volumes[k] * (r0 * ki + (pw[k] - pb_[k]) * inv_r0) * ctx.kernel.gradient(ctx.separation(x[i], b.positions[k]));
        } else {
          for (const std::uint32_t k : ctx.boundary_neighbors.of(i))
            s += wf * r0 * b.volumes[k] * ki * ctx.kernel.gradient(ctx.separation(x[i], b.positions[k]));
        }
        const vec3 dv = -dt * s;
        vw_[i] += dv;
        dvp_[i] += dv;
        kappa_[i] += dk_[i];
      });
      if (extrapolated) std::copy(pw.begin(), pw.end(), pb_.begin());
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
    // Warm start: dk_ = the stored stiffness (scaled by `scale`), kappa_ = 0 and the wall pressures 0, then one
    // apply() (always with an extrapolated wall, whose hydrostatic part pushes at zero stiffness too).
    auto warm = [&](const std::vector<real>& by_id, real scale, wall_model w, bool hydrostatic) {
      std::fill(kappa_.begin(), kappa_.end(), real(0));
      const bool extrapolated = w == wall_model::extrapolated;
      if (extrapolated) pb_.assign(nb, real(0));
      bool any = false;
      if (settings.warm_start) {
        any = parallel_reduce_each(
            n, false,
            [&](std::size_t i) {
              const std::size_t id = ids[i];
              const real k = id < by_id.size() ? by_id[id] * scale : real(0);
              dk_[i] = std::isfinite(k) && k > 0 ? k : real(0);
              return dk_[i] > 0;
            },
            [](bool a, bool c) { return a || c; });
      } else {
        std::fill(dk_.begin(), dk_.end(), real(0));
      }
      if (any || extrapolated) apply(w, hydrostatic);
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
      warm(kappav_by_id_, settings.warm_start_factor, wv, false);
      for (;;) {
        // The residual and the speculative increment (applied only if the loop goes on).
        const error_sums s = parallel_reduce_each(
            n, error_sums{},
            [&](std::size_t i) {
              const real d = density_rate(i);
              dk_[i] = std::max(real(0), kappa_[i] + omega * alphav_[i] * d / dt) - kappa_[i];
              // Complementarity residual: compression still to remove, or stiffness pushing where the fluid
              // already expands (what the projected update would take back), as a relative density change.
              const real c =
                  (alphav_[i] > 0 ? std::abs(dk_[i]) * dt / (omega * alphav_[i]) : std::max(real(0), d)) * dt / ctx.rest_density(i);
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
        apply(wv, false);
        ++div_it;
      }
      store(kappav_by_id_, share);
      std::swap(kappa_, kappav_);
    } else {
      kappav_.assign(n, real(0));
    }

    // 3. Constant-density solve on v* = v + dv_div + dt a.
    parallel_for_each(n, [&](std::size_t i) { vw_[i] += dt * ctx.acceleration[i]; });
    warm(kappa_by_id_, settings.warm_start_factor, wd, true);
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
      apply(wd, true);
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

  /// Lists what this policy carries from one sub-step to the next, for save_state() and restore_state()
  /// (core/state_archive.hpp).
  template <class Archive>
  void state(Archive& a) {
    a(kappa_by_id_, kappav_by_id_, stats_);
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
  std::vector<real> alpha_, alphav_, kappa_, kappav_, kw_, dk_;
  std::vector<real> pk_, pb_;         // fluid pressures of kappa_ + dk_ (Pa); applied wall pressures (Pa)
  extrapolated_wall_pressure walls_;  // the wall -> fluid lists of both solves
  std::vector<vec3> vw_, dvp_;
  std::vector<real> kappa_by_id_, kappav_by_id_;  // density and divergence stiffness by particle id, m^2/s^2
  statistics stats_;
};

static_assert(pressure_policy<dfsph>);

}  // namespace pressure

PAINTSPH_NAMESPACE_END
