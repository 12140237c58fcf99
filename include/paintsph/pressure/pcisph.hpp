#pragma once
/// @file
/// pressure::pcisph: predictive-corrective incompressible SPH (Solenthaler & Pajarola 2009).
///
/// Each iteration predicts v* = v + dt (a + a_p) and x* = x + dt v*, evaluates the density at x*, raises
/// the pressure by delta * (rho* - rho0) (clamped at >= 0 so the free surface never pulls), and recomputes
/// the pressure acceleration a_p at the current positions. delta comes from a full prototype neighbourhood
/// on the lattice of the particle spacing.
///
/// Convergence is measured on compression only (each particle's error clamped at >= 0), because the
/// signed mean is pulled down by under-dense free-surface particles and stops the solver too early.
/// The loop stops after at least `min_iterations` when the MEAN compression is at or under `tolerance` and the
/// largest one at or under `max_tolerance` (the mean alone accepts 36-66% local compression as converged).
/// Each sub-step starts from zero pressure unless warm_start is set.
///
/// Walls carry the pressure extrapolated from the fluid next to them (Adami et al. 2012, wall_pressure.hpp),
/// recomputed after every correction; `wall = wall_model::mirrored` gives the earlier p_b = p_i, which pumps
/// energy into a resting column (docs/architecture.md, "Wall pressure").

#include <algorithm>
#include <cmath>
#include <span>
#include <type_traits>
#include <vector>

#include "paintsph/core/parallel.hpp"
#include "paintsph/neighbor/pair_sums.hpp"
#include "paintsph/policies.hpp"
#include "paintsph/pressure/pressure_force.hpp"
#include "paintsph/pressure/wall_pressure.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace pressure {

/// Sum over a full prototype neighbourhood (cubic lattice of `spacing`, origin excluded) of
/// |sum grad W|^2 + sum |grad W|^2, in 1/m^8: the denominator of PCISPH's delta.
template <class Kernel>
[[nodiscard]] real prototype_gradient_sum(const Kernel& k, real spacing) {
  const int n = static_cast<int>(std::ceil(k.support() / spacing)) + 1;
  vec3 sum = vec3::Zero();
  real sq = 0;
  for (int z = -n; z <= n; ++z)
    for (int y = -n; y <= n; ++y)
      for (int x = -n; x <= n; ++x) {
        const vec3 g = k.gradient(vec3(real(x), real(y), real(z)) * spacing);
        sum += g;
        sq += g.squaredNorm();
      }
  return sum.squaredNorm() + sq;
}

/// prototype_gradient_sum of the current kernel and spacing, recomputed only when either changes (pcisph, dfsph).
class prototype_gradient_cache {
 public:
  /// The sum for kernel `k` and `spacing` (m), 1/m^8.
  template <class Kernel>
  [[nodiscard]] real get(const Kernel& k, real spacing) {
    if (sum_ <= 0 || spacing_ != spacing || support_ != k.support()) {
      sum_ = prototype_gradient_sum(k, spacing);
      spacing_ = spacing;
      support_ = k.support();
    }
    return sum_;
  }

 private:
  real sum_ = 0, spacing_ = 0, support_ = 0;
};

/// PCISPH pressure solver.
class pcisph {
 public:
  static constexpr bool enabled = true;            ///< always runs
  static constexpr bool constraint_solver = true;  ///< its acceleration holds the density (not in the force limit)
  /// Settings.
  struct settings_type {
    real tolerance = real(0.01);  ///< eta: the mean relative compression must be <= this to stop, in [1e-6, 1)
    /// and the largest relative compression of any particle <= this, in [tolerance, 1). With the mean alone the
    /// bottom corners of a resting column sat 2-4% compressed and later needed the 100-iteration cap.
    real max_tolerance = real(0.01);
    std::size_t min_iterations = 3;    ///< at least this many corrections, in [1, max_iterations]
    std::size_t max_iterations = 100;  ///< cap; the step flags pressure_not_converged when reached, in [1, 10000]
    bool warm_start = false;           ///< start from the previous sub-step's pressure (off: it lets pressure noise
                                       ///< accumulate across sub-steps; a settled column moved at 0.27 m/s against
                                       ///< 0.06 m/s cold, tests/simulation/frame_test.cpp's scene)
    real relaxation = 1;               ///< omega in p += omega * delta * (rho* - rho0), in [1e-3, 1]; 1 is Solenthaler's
                                       ///< update, which overshoots the short-wavelength modes and diverges slowly
    /// Gravity limit dt <= gravity_dt_factor * sqrt(h / |g|), in [0, 1]; 0 = no such limit. The predict-correct
    /// loop stops converging on fluid at rest when a sub-step's free-fall displacement g dt^2 grows past about 1%
    /// of h: a 1 cm column (h = 2 cm) ran unflagged for 3 s at dt = 2.3 and 3 ms, and at 4.5 ms (the 0.1 force
    /// limit) hit the 100-iteration cap after 0.08 s and threw a particle out of the tank; with the warm start
    /// it diverges at 4.5 ms too (bench/sweeps/column_depth_sweep). 0.05 gives 2.3 ms there.
    real gravity_dt_factor = real(0.05);
    wall_model wall = wall_model::extrapolated;  ///< the wall pressure (see the file comment)
    /// Throws config_error when out of range.
    void validate() const {
      validate::in_range("pcisph.tolerance", tolerance, real(1e-6), real(0.999));
      validate::in_range("pcisph.max_tolerance", max_tolerance, tolerance, real(0.999));
      validate::in_range("pcisph.max_iterations", max_iterations, std::size_t{1}, std::size_t{10000});
      validate::in_range("pcisph.min_iterations", min_iterations, std::size_t{1}, max_iterations);
      validate::in_range("pcisph.relaxation", relaxation, real(1e-3), real(1));
      validate::in_range("pcisph.gravity_dt_factor", gravity_dt_factor, real(0), real(1));
      require_pressure_field_wall("pcisph.wall", wall);
    }
  };
  settings_type settings;  ///< settings

  /// Iterates to the tolerance and adds the pressure acceleration to ctx.acceleration.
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
    const auto p = f.pressures();
    xp_.resize(n);
    ap_.resize(n);
    err_.resize(n);
    if (!settings.warm_start) std::fill(p.begin(), p.end(), real(0));

    // Pressure acceleration at the current positions with the current densities (the symmetric form
    // p_i/rho_i^2 + p_j/rho_j^2; pressure_force.hpp), the wall pressure updated from the fluid's first.
    const auto rho = f.densities();
    const bool extrapolated = settings.wall == wall_model::extrapolated;
    if (extrapolated) walls_.prepare(ctx);
    auto pressure_accel = [&] {
      std::span<const real> pw;
      if (extrapolated) {
        walls_.update(p);
        pw = walls_.pressures();
      }
      pressure_accelerations(ctx, x, m, p, rho, pw, ap_, false);
    };
    // Without a warm start p = 0, so the first pressure acceleration is zero but for the walls' hydrostatic part,
    // which the first correction adds: skip that neighbour pass.
    if (settings.warm_start)
      pressure_accel();
    else
      std::fill(ap_.begin(), ap_.end(), vec3::Zero());

    const bool compiled = neighbor::uses_compiled_pair_sums(ctx);
    const neighbor::density_inputs predicted = neighbor::density_inputs_of(ctx, xp_);
    for (;;) {
      // Predict positions and their density error.
      parallel_for_each(n, [&](std::size_t i) { xp_[i] = x[i] + dt * (v[i] + dt * (ctx.acceleration[i] + ap_[i])); });
      // (The compiled loop of neighbor/pair_sums.hpp for the cubic spline without periodic axes.)
      if (compiled) {
        if constexpr (std::is_same_v<std::remove_cvref_t<decltype(ctx.kernel)>, kernels::cubic_spline>)
          neighbor::density_error_sum(ctx.kernel, predicted, err_);
      } else {
        neighbor::generic_density_sum(ctx.kernel, ctx.periodic, predicted, err_, true);
      }
      measure_compression(
          n, [&](std::size_t i) { return err_[i] / ctx.rest_density(i); }, res);
      if (res.iterations >= settings.min_iterations && res.mean_error <= settings.tolerance && res.max_error <= settings.max_tolerance)
        break;
      if (res.iterations >= settings.max_iterations) {
        res.converged = false;
        break;
      }
      // Correct the pressure and recompute its acceleration.
      parallel_for_each(n, [&](std::size_t i) {
        const real r0i = ctx.rest_density(i);
        const real delta = settings.relaxation * r0i * r0i / (real(2) * dt * dt * m[i] * m[i] * grad_sum);
        p[i] = std::max(real(0), p[i] + delta * err_[i]);
      });
      pressure_accel();
      ++res.iterations;
    }
    parallel_for_each(n, [&](std::size_t i) { ctx.acceleration[i] += ap_[i]; });
    return res;
  }

  /// gravity_dt_factor * sqrt(h / |g|), s (no limit without gravity); the CFL and force limits apply too.
  template <class Ctx>
  [[nodiscard]] real max_dt(const Ctx& ctx) const noexcept {
    const real g = ctx.gravity.norm();
    return g > 0 && settings.gravity_dt_factor > 0 ? settings.gravity_dt_factor * std::sqrt(ctx.kernel.support() / g) : no_dt_limit;
  }

 private:
  prototype_gradient_cache grad_sum_;
  std::vector<vec3> xp_, ap_;
  std::vector<real> err_;
  extrapolated_wall_pressure walls_;
};

static_assert(pressure_policy<pcisph>);

}  // namespace pressure

PAINTSPH_NAMESPACE_END
