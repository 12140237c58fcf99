#pragma once
/// @file
/// diffusion::fick: Fick diffusion of the K pigment concentrations with a constant diffusivity per material
/// (fluid_material::diffusivity), the paper's Eq. 6-7 in the conservative pairwise form of pairwise.hpp.
///
/// Between particles of two materials the harmonic mean 2 D_i D_j / (D_i + D_j) is used, the series
/// conductance of the two media: it keeps the flux continuous across a binder/solvent interface, and a
/// material with D = 0 neither gives nor takes pigment. All K pigments share the material's D.
///
/// Time step. The simulation calls apply() after integration, so pigment moves with the particles
/// (advection) and apply() adds the diffusion of one flow sub-step ctx.dt. Explicit diffusion is limited to
///   dt_limit = min(dt_factor h^2 / D_max, 0.5 / max_i sum_j |b_ij D_ij|)
/// (h = kernel support, D_max the largest material diffusivity; the second term is the monotonicity bound of
/// pairwise.hpp, which only binds on strongly compressed or disordered particles). With `subcycle` on (the
/// default) max_dt() returns no_dt_limit and apply() takes ceil(ctx.dt / dt_limit) equal sub-cycles, so a
/// fast-diffusing scene does not shrink the flow step. With `subcycle` off, max_dt() returns
/// dt_factor h^2 / D_max to the adaptive step instead; apply() still sub-cycles if it is ever handed a longer
/// step (fixed_dt), so it never runs unstable.

#include <algorithm>
#include <cstddef>
#include <vector>

#include "paintsph/core/step_interval.hpp"
#include "paintsph/core/validate.hpp"
#include "paintsph/diffusion/pairwise.hpp"
#include "paintsph/policies.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace diffusion {

/// Constant-diffusivity Fick diffusion.
class fick {
 public:
  static constexpr bool enabled = true;  ///< runs after integration every sub-step
  /// Settings.
  struct settings_type {
    real dt_factor = real(0.1);  ///< explicit limit dt <= dt_factor h^2 / D_max (h = support), dimensionless, in [1e-4, 0.5]
    bool renormalize = true;     ///< scale the Laplacian so that it is exact for quadratic fields (pairwise.hpp); off = plain Brookshaw sum
    bool subcycle = true;        ///< true: sub-cycle inside apply(); false: limit the flow step through max_dt()
    /// Diffusion steps at most this often, s, in [0, 1]; 0 = every sub-step (the default). With an interval it waits
    /// until the sub-steps since its last step add up to it and then diffuses over their sum (sub-cycled to the
    /// explicit limit as always): the particles carry their pigment meanwhile (core/step_interval.hpp).
    real interval = 0;
    /// Throws config_error when out of range.
    void validate() const {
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

  /// no_dt_limit when sub-cycling, else dt_factor h^2 / D_max, s.
  template <class Ctx>
  [[nodiscard]] real max_dt(const Ctx& ctx) const {
    if (settings.subcycle || ctx.fluid.pigment_count() == 0) return no_dt_limit;
    const real d_max = largest_diffusivity(ctx);
    if (!(d_max > real(0))) return no_dt_limit;
    const real h = ctx.kernel.support();
    return settings.dt_factor * h * h / d_max;
  }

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
    if (k == 0 || f.size() == 0 || !(ctx.dt > real(0))) return;
    const real d_max = largest_diffusivity(ctx);
    if (!(d_max > real(0))) return;
    const auto mat = f.materials();
    const auto& nl = ctx.fluid_neighbors;
    diffusivity_.resize(f.size());
    parallel_for_each(f.size(), [&](std::size_t i) { diffusivity_[i] = ctx.materials[mat[i]].diffusivity; });
    const real* const d = diffusivity_.data();
    const real row = build_pair_coefficients(ctx, coef_, settings.renormalize, pair_scratch_,
                                             [d](std::size_t i, std::size_t j) { return d[i] == d[j] ? d[i] : harmonic_mean(d[i], d[j]); });
    const real h = ctx.kernel.support();
    real limit = settings.dt_factor * h * h / d_max;
    if (row > real(0)) limit = std::min(limit, real(0.5) / row);
    last_limit_ = limit;
    run_subcycles(f.concentrations(), remainder_values(f, remainder_field_), nl, k, ctx.dt, limit);
  }

  template <class Ctx>
  static real largest_diffusivity(const Ctx& ctx) {
    real d = 0;
    for (const auto& m : ctx.materials) d = std::max(d, m.diffusivity);
    return d;
  }

  void run_subcycles(std::span<real> c, std::span<real> remainder, const neighbor::neighbor_lists& nl, std::size_t k, real dt, real limit) {
    const std::size_t n = subcycle_count(dt, limit);
    const real dts = dt / static_cast<real>(n);
    scratch_.resize(c.size());
    std::span<real> src = c, dst = scratch_;
    for (std::size_t s = 0; s < n; ++s) {
      euler_step(nl, coef_, src, dst, k, dts, remainder);
      std::swap(src, dst);
    }
    if (src.data() != c.data()) std::copy(src.begin(), src.end(), c.begin());
    last_subcycles_ = n;
    total_subcycles_ += n;
  }

  pair_scratch pair_scratch_;
  std::vector<real> diffusivity_, coef_, scratch_;
  std::size_t last_subcycles_ = 0, total_subcycles_ = 0;
  real last_limit_ = 0;
  step_interval clock_;                                   // sub-steps since the last diffusion step (settings.interval)
  std::size_t remainder_field_ = particle_set::no_field;  // add_fields()
};

static_assert(step_policy<fick>);

}  // namespace diffusion

PAINTSPH_NAMESPACE_END
