#pragma once
/// @file
/// diffusion::curvature_fick: Fick diffusion with the paper's curvature-based diffusivity (Eq. 8),
///   D = omega_D (-lap c) / |grad c|,
/// per pigment (it depends on that pigment's field), omega_D per material (fluid_material::diffusivity_weight).
///
/// Evaluation, per sub-cycle and per pigment:
/// - lap c_i = sum_j b_ij (c_i - c_j) with the pair coefficients of pairwise.hpp, and
///   grad c_i = sum_j (m_j/rho_j) (c_j - c_i) grad W_ij (difference form: zero in a uniform field);
/// - kappa_i = -lap c_i / max(|grad c_i|, gradient_floor / h), 1/m. The floor is the guard where |grad c| -> 0:
///   there kappa takes the sign of -lap c with a bounded magnitude, so a smooth maximum (where Eq. 8 tends to
///   +infinity) ends up at D_max and a flat region, where lap c = 0 too, at 0;
/// - the pair diffusivity is Eq. 8 at the pair midpoint,
///   D_ij = clamp(omega_ij * (kappa_i + kappa_j) / 2, 0, max_diffusivity),
///   with omega_ij = 2 omega_i omega_j / (omega_i + omega_j), the harmonic mean over materials (as fick does
///   for D: a material with omega_D = 0 takes no part), and the arithmetic mean of the curvature, which is a
///   smooth field, not a material property. D_ij is symmetric, so pigment is conserved exactly.
///   Why not the harmonic mean of particle D's: Eq. 8 is <= 0 on the outer half of every front (where lap c > 0),
///   so after the clamp D_i = 0 there and a harmonic mean would freeze every front in place.
/// - one explicit Euler step as in fick.
///
/// The result: diffusion is fast where the pigment field is convex (-lap c > 0: the body of a blob, the tip of
/// a bulge) and stops where it is concave, which amplifies small irregularities of the front instead of
/// smoothing them (the irregular fronts of the paper's Figure 3). The front itself moves only by the
/// averaging with the inner side, so it stays sharp.
///
/// Time step: as fick with D_max = settings.max_diffusivity (the clamp is what makes the explicit limit finite):
/// dt_limit = min(dt_factor h^2 / max_diffusivity, 0.5 / (max_diffusivity max_i sum_j |b_ij|)); apply() takes
/// ceil(ctx.dt / dt_limit) sub-cycles, recomputing D in each. max_diffusivity therefore sets the cost.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "paintsph/core/step_interval.hpp"
#include "paintsph/core/validate.hpp"
#include "paintsph/diffusion/pairwise.hpp"
#include "paintsph/policies.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace diffusion {

/// Curvature-based (Eq. 8) Fick diffusion.
class curvature_fick {
 public:
  static constexpr bool enabled = true;  ///< runs after integration every sub-step
  /// Settings.
  struct settings_type {
    real max_diffusivity = real(1e-5);  ///< D_max, upper clamp of Eq. 8's D, m^2/s, in [1e-15, 1]; sets the explicit limit
    real gradient_floor = real(1e-3);   ///< |grad c| guard g0 = gradient_floor / h (c is a mass fraction), dimensionless, in [1e-9, 1]
    real dt_factor = real(0.1);         ///< explicit limit dt <= dt_factor h^2 / D_max, dimensionless, in [1e-4, 0.5]
    bool renormalize = true;  ///< scale the Laplacian so that it is exact for quadratic fields (pairwise.hpp); off = plain Brookshaw sum
    bool subcycle = true;     ///< true: sub-cycle inside apply(); false: limit the flow step through max_dt()
    /// Diffusion steps at most this often, s, in [0, 1]; 0 = every sub-step (the default). With an interval it waits
    /// until the sub-steps since its last step add up to it and then diffuses over their sum (sub-cycled to the
    /// explicit limit as always): the particles carry their pigment meanwhile (core/step_interval.hpp).
    real interval = 0;
    /// Throws config_error when out of range.
    void validate() const {
      validate::in_range("diffusion.max_diffusivity", max_diffusivity, real(1e-15), real(1));
      validate::in_range("diffusion.gradient_floor", gradient_floor, real(1e-9), real(1));
      validate::in_range("diffusion.dt_factor", dt_factor, real(1e-4), real(0.5));
      validate::in_range("diffusion.interval", interval, real(0), real(1));
    }
  };
  settings_type settings;  ///< settings

  /// Diffuses ctx.fluid's concentrations over ctx.dt seconds (or, with settings.interval, over the sub-steps since the
  /// last diffusion step once they add up to the interval).
  template <class Ctx>
  void apply(Ctx& ctx) {
    run_at_interval(clock_, settings.interval, ctx, [&] { diffuse(ctx); });
  }

  /// In float builds, adds the particle field "diffusion.remainder" (one real per pigment) that carries each
  /// update's rounding error to the next (add_carried); double builds need none. The builder calls it.
  void add_fields(particle_set& f) { remainder_field_ = add_remainder_field(f); }

  /// no_dt_limit when sub-cycling, else dt_factor h^2 / max_diffusivity, s.
  template <class Ctx>
  [[nodiscard]] real max_dt(const Ctx& ctx) const {
    if (settings.subcycle || ctx.fluid.pigment_count() == 0 || !any_weight(ctx)) return no_dt_limit;
    const real h = ctx.kernel.support();
    return settings.dt_factor * h * h / settings.max_diffusivity;
  }

  /// Curvature kappa = -lap c / max(|grad c|, g0) of the last sub-cycle's input field, 1/m, per particle and
  /// pigment (particle-major, like particle_set::concentrations()); omega_D * kappa clamped is Eq. 8's D.
  [[nodiscard]] std::span<const real> curvature() const noexcept { return kappa_; }
  /// The sub-cycle length limit dt_limit of the last diffusion step (0 when nothing diffused), s.
  [[nodiscard]] real last_limit() const noexcept { return last_limit_; }
  /// Sub-cycles taken by the last diffusion step (0 when nothing diffused).
  [[nodiscard]] std::size_t last_subcycles() const noexcept { return last_subcycles_; }
  /// Sub-cycles taken since construction.
  [[nodiscard]] std::size_t total_subcycles() const noexcept { return total_subcycles_; }

  /// Lists what this policy carries from one sub-step to the next, for save_state() and restore_state()
  /// (core/state_archive.hpp).
  template <class Archive>
  void state(Archive& a) {
    a(last_subcycles_, total_subcycles_, last_limit_, clock_);
  }

 private:
  // One diffusion step over ctx.dt.
  template <class Ctx>
  void diffuse(Ctx& ctx) {
    auto& f = ctx.fluid;
    const std::size_t k = f.pigment_count();
    last_subcycles_ = 0;
    last_limit_ = 0;
    if (k == 0 || f.size() == 0 || !(ctx.dt > real(0)) || !any_weight(ctx)) return;
    const auto mat = f.materials();
    const auto x = f.positions();
    const auto& nl = ctx.fluid_neighbors;
    omega_.resize(f.size());
    parallel_for_each(f.size(), [&](std::size_t i) { omega_[i] = ctx.materials[mat[i]].diffusivity_weight; });
    pair_omega_.resize(nl.pairs());
    // b_ij stays unscaled: it is also the Laplacian in kappa. omega_ij is applied in the update.
    const real row_b = build_pair_coefficients(
        ctx, coef_, settings.renormalize, pair_scratch_, [](std::size_t, std::size_t) { return real(1); }, &grad_);
    parallel_for_each(f.size(), [&](std::size_t i) {
      const real wi = omega_[i];
      for (std::uint32_t p = nl.offsets[i]; p < nl.offsets[i + 1]; ++p) {
        const real wj = omega_[nl.indices[p]];
        pair_omega_[p] = wi == wj ? wi : harmonic_mean(wi, wj);
      }
    });
    const real h = ctx.kernel.support();
    const real d_max = settings.max_diffusivity;
    real limit = settings.dt_factor * h * h / d_max;
    const real row = row_b * d_max;
    if (row > real(0)) limit = std::min(limit, real(0.5) / row);
    last_limit_ = limit;
    const std::size_t n = subcycle_count(ctx.dt, limit);
    const real dts = ctx.dt / static_cast<real>(n);
    const auto c = f.concentrations();
    scratch_.resize(c.size());
    kappa_.resize(c.size());
    std::span<real> src = c, dst = scratch_;
    const real g0 = settings.gradient_floor / h;
    const std::span<real> remainder = remainder_values(f, remainder_field_);
    for (std::size_t s = 0; s < n; ++s) {
      dispatch(k, [&]<std::size_t KC>() {
        curvature_pass<KC>(x, nl, src, k, g0, ctx.periodic);
        update_pass<KC>(nl, src, dst, k, d_max, dts, remainder);
      });
      std::swap(src, dst);
    }
    if (src.data() != c.data()) std::copy(src.begin(), src.end(), c.begin());
    last_subcycles_ = n;
    total_subcycles_ += n;
  }

  template <class Ctx>
  static bool any_weight(const Ctx& ctx) {
    for (const auto& mm : ctx.materials)
      if (mm.diffusivity_weight > real(0)) return true;
    return false;
  }

  template <class F>
  static void dispatch(std::size_t k, F&& f) {
    switch (k) {
      case 1:
        f.template operator()<1>();
        break;
      case 2:
        f.template operator()<2>();
        break;
      case 3:
        f.template operator()<3>();
        break;
      case 4:
        f.template operator()<4>();
        break;
      case 8:
        f.template operator()<8>();
        break;
      default:
        f.template operator()<0>();
        break;
    }
  }

  // kappa_ = -lap c / max(|grad c|, g0) per particle and pigment.
  template <std::size_t KC>
  void curvature_pass(std::span<const vec3> x, const neighbor::neighbor_lists& nl, std::span<const real> c, std::size_t k_count, real g0,
                      const neighbor::periodic_box& periodic) {
    parallel_for_each(nl.queries(), [&](std::size_t i) {
      const std::uint32_t p0 = nl.offsets[i], p1 = nl.offsets[i + 1];
      if constexpr (KC > 0) {
        real lap[KC] = {};
        vec3 grad[KC];
        for (std::size_t q = 0; q < KC; ++q) grad[q] = vec3::Zero();
        const real* ci = c.data() + i * KC;
        for (std::uint32_t p = p0; p < p1; ++p) {
          const std::size_t j = nl.indices[p];
          const real* cj = c.data() + j * KC;
          const vec3 gd = grad_[p] * periodic.separation(x[i], x[j]);
          for (std::size_t q = 0; q < KC; ++q) {
            const real dc = ci[q] - cj[q];
            lap[q] += coef_[p] * dc;
            grad[q] -= dc * gd;
          }
        }
        for (std::size_t q = 0; q < KC; ++q) kappa_[i * KC + q] = -lap[q] / std::max(grad[q].norm(), g0);
      } else {
        for (std::size_t q = 0; q < k_count; ++q) {
          const real ci = c[i * k_count + q];
          real lap = 0;
          vec3 grad = vec3::Zero();
          for (std::uint32_t p = p0; p < p1; ++p) {
            const std::size_t j = nl.indices[p];
            const real dc = ci - c[j * k_count + q];
            lap += coef_[p] * dc;
            grad -= (dc * grad_[p]) * periodic.separation(x[i], x[j]);
          }
          kappa_[i * k_count + q] = -lap / std::max(grad.norm(), g0);
        }
      }
    });
  }

  // dst = src + dt sum_j b_ij D_ij (src_i - src_j), D_ij = clamp(omega_ij (kappa_i + kappa_j)/2, 0, d_max).
  template <std::size_t KC>
  void update_pass(const neighbor::neighbor_lists& nl, std::span<const real> src, std::span<real> dst, std::size_t k_count, real d_max,
                   real dt, std::span<real> remainder) const {
    real* const rem = remainder.empty() ? nullptr : remainder.data();
    parallel_for_each(nl.queries(), [&](std::size_t i) {
      const std::uint32_t p0 = nl.offsets[i], p1 = nl.offsets[i + 1];
      if constexpr (KC > 0) {
        real acc[KC] = {};
        const real* ci = src.data() + i * KC;
        const real* ki = kappa_.data() + i * KC;
        for (std::uint32_t p = p0; p < p1; ++p) {
          const std::size_t j = nl.indices[p];
          const real* cj = src.data() + j * KC;
          const real* kj = kappa_.data() + j * KC;
          const real b = coef_[p], w = real(0.5) * pair_omega_[p];
          for (std::size_t q = 0; q < KC; ++q) {
            const real d = std::clamp(w * (ki[q] + kj[q]), real(0), d_max);
            acc[q] += b * d * (ci[q] - cj[q]);
          }
        }
        for (std::size_t q = 0; q < KC; ++q) dst[i * KC + q] = add_carried(ci[q], dt * acc[q], rem ? rem + i * KC + q : nullptr);
      } else {
        for (std::size_t q = 0; q < k_count; ++q) {
          const std::size_t iq = i * k_count + q;
          real acc = 0;
          for (std::uint32_t p = p0; p < p1; ++p) {
            const std::size_t jq = std::size_t{nl.indices[p]} * k_count + q;
            const real d = std::clamp(real(0.5) * pair_omega_[p] * (kappa_[iq] + kappa_[jq]), real(0), d_max);
            acc += coef_[p] * d * (src[iq] - src[jq]);
          }
          dst[iq] = add_carried(src[iq], dt * acc, rem ? rem + iq : nullptr);
        }
      }
    });
  }

  pair_scratch pair_scratch_;
  std::vector<real> coef_, grad_, omega_, pair_omega_, scratch_, kappa_;
  std::size_t last_subcycles_ = 0, total_subcycles_ = 0;
  real last_limit_ = 0;
  step_interval clock_;                                   // sub-steps since the last diffusion step (settings.interval)
  std::size_t remainder_field_ = particle_set::no_field;  // add_fields()
};

static_assert(step_policy<curvature_fick>);

}  // namespace diffusion

PAINTSPH_NAMESPACE_END
