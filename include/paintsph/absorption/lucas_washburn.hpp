#pragma once
/// @file
/// absorption::lucas_washburn: liquid soaks into paper (Lee et al. 2013, §4.3, Eq. 9-10) and leaves its
/// pigment on the surface (§5.2).
///
/// Per sub-step, after integration (step_context.hpp):
///  1. Contact. A liquid particle touches paper when its nearest paper boundary particle (from
///     ctx.boundary_neighbors, kinds == paper) is within contact_distance * spacing. That paper
///     particle's material (ctx.papers[boundary.papers[k]]) and the absorbency texture at the liquid
///     particle's (x, z) apply.
///  2. Penetration. If the sheet absorbs (r_c > 0, absorbency > 0, pores under the particle not full)
///     and the liquid can be absorbed (absorbable_fraction > 0), the particle's l (particle_set::
///     penetrations()) advances by Eq. 9 in its exact l^2 form (washburn.hpp): l^2 += k dt with
///     k = (P_h + P_c)(r_c^2 + 4 eps r_c)/(4 mu) * absorbency. A fresh contact starts at l0 =
///     settings.initial_penetration (the ODE is singular at l = 0; 1 um changes l(0.1 s) of water in a
///     1 um capillary by 1e-7 relative). P_c = 2 gamma cos(theta)/r_c. P_h is the particle's own SPH
///     pressure, clamped to [0, rho0 |g| max_column] (it is rho0 |g| times the liquid column above a
///     resting particle; the clamp keeps impact spikes out), or 0 with hydrostatic = none.
///     A particle that loses contact keeps its l and resumes from it on its next contact.
///  3. Absorption criterion. The particle's liquid fills pores under its footprint A = V^(2/3)
///     (V = m / rho0) to the depth l at porosity phi: absorbed_volumes() = phi A l. When that reaches its
///     absorbable volume f V (f = fluid_material::absorbable_fraction), i.e. when l >= f V^(1/3) / phi, the
///     particle is flagged in ctx.remove. Its f V of liquid goes into the sheet (boundary_set::wetness of
///     the paper particles around it, kernel-weighted, and the map's wetness); its (1 - f) V of binder stays
///     on the surface as residue (the map's residue height); all its pigment m c_k stays on the surface
///     (boundary_set::deposited, kernel-weighted, and the map's pigment). The sheet's pores hold
///     phi * thickness of liquid per area: with `saturation` on, a cell whose wetness reached that stops
///     absorbing (the rest of the drop stays as a puddle), so thickness and porosity bound what a sheet can take.
///  4. Contact deposition (§5.2: paper takes on pigment density where liquid touches it). A particle in
///     contact with an absorbing sheet settles the fraction 1 - exp(-deposition_rate dt) of each of its
///     pigments onto the paper every sub-step (its concentration drops by the same amount).
///
/// Everything moved is conserved: pigment in the fluid + on the paper, and liquid volume in the fluid +
/// wetness + residue, equal their initial totals to round-off (tests/absorption).
///
/// Parallelism: step 1-3 run in parallel in gather form (each particle writes its own slots). The scatter
/// onto paper particles and the map (step 3-4 transfers) runs serially in particle order, which keeps it
/// deterministic without atomics; it touches only particles in contact (see bench/README.md "Absorption").
///
/// Caveats: the map assumes horizontal sheets (normal +y) and covers all paper particles of the scene
/// (set up on the first sub-step). It lives in this policy, so advance()'s roll-back on a non-finite state
/// (which restores particles and boundary) does not undo its last transfers.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "paintsph/absorption/paper_map.hpp"
#include "paintsph/absorption/washburn.hpp"
#include "paintsph/core/parallel.hpp"
#include "paintsph/policies.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace absorption {

/// Where the hydrostatic pressure P_h of Eq. 9 comes from.
enum class hydrostatic_model : std::uint8_t {
  none,               ///< P_h = 0: capillary pressure only
  particle_pressure,  ///< P_h = the particle's SPH pressure, clamped to [0, rho0 |g| max_column]
};

/// Counters of the policy since construction (or reset_statistics()).
struct absorption_statistics {
  std::size_t contacts = 0;      ///< liquid particles in contact with absorbing paper in the last sub-step
  std::size_t absorbing = 0;     ///< of those, particles whose penetration advanced
  std::size_t absorbed = 0;      ///< particles absorbed (removed), total
  double absorbed_volume = 0;    ///< liquid volume moved into paper, m^3, total
  double residue_volume = 0;     ///< binder volume left on the surface, m^3, total
  double deposited_pigment = 0;  ///< pigment moved onto paper, kg, total over pigments
};

/// The Lucas-Washburn absorption policy (see the file comment for the model).
class lucas_washburn {
 public:
  static constexpr bool enabled = true;  ///< always runs
  /// Settings.
  struct settings_type {
    real initial_penetration = real(1e-6);  ///< l0 of a fresh contact, m, in [1e-9, 1e-3]
    real contact_distance = real(1.5);      ///< contact when a paper particle is within this many spacings, in [0.1, 4] (and within h)
    hydrostatic_model hydrostatic = hydrostatic_model::particle_pressure;  ///< source of P_h
    real max_column = real(0.05);                                          ///< cap of P_h as a liquid column height, m, in [0, 100]
    real deposition_rate = real(1);  ///< pigment settling rate in contact with absorbing paper, 1/s, in [0, 1e4]
    bool saturation = true;          ///< a cell stops absorbing once its wetness reaches porosity * thickness
    real map_cell = 0;               ///< paper map cell edge, m, in [0, 1]; 0 = the particle spacing

    /// Throws config_error naming the field when out of range.
    void validate() const {
      validate::in_range("absorption.initial_penetration", initial_penetration, real(1e-9), real(1e-3));
      validate::in_range("absorption.contact_distance", contact_distance, real(0.1), real(4));
      validate::in_range("absorption.max_column", max_column, real(0), real(100));
      validate::in_range("absorption.deposition_rate", deposition_rate, real(0), real(1e4));
      validate::in_range("absorption.map_cell", map_cell, real(0), real(1));
    }
  };
  settings_type settings;  ///< settings

  /// The paper pigment/residue/wetness map (invalid until the first sub-step with paper particles).
  [[nodiscard]] const paper_map& map() const noexcept { return map_; }
  /// Writable map (e.g. to clear it between strokes).
  [[nodiscard]] paper_map& map() noexcept { return map_; }
  /// Counters.
  [[nodiscard]] const absorption_statistics& statistics() const noexcept { return stats_; }
  /// Zeroes the totals.
  void reset_statistics() noexcept { stats_ = {}; }

  /// Advances penetration, deposits pigment and flags absorbed particles (see the file comment).
  template <class Ctx>
  void apply(Ctx& ctx) {
    auto& f = ctx.fluid;
    auto& b = ctx.boundary;
    const std::size_t n = f.size();
    stats_.contacts = 0;
    stats_.absorbing = 0;
    if (n == 0 || b.size() == 0 || ctx.papers.empty()) return;
    if (!map_.valid() && !init_map(ctx)) return;

    const auto x = f.positions();
    const auto m = f.masses();
    const auto p = f.pressures();
    const auto mat = f.materials();
    const auto pen = f.penetrations();
    const auto absorbed = f.absorbed_volumes();
    const real h = ctx.kernel.support();
    const real reach = std::min(settings.contact_distance * ctx.spacing, h);
    const real reach2 = reach * reach;
    const double dt = static_cast<double>(ctx.dt);
    const double l0 = static_cast<double>(settings.initial_penetration);
    const double g = static_cast<double>(ctx.gravity.norm());
    const double column = static_cast<double>(settings.max_column);
    const bool use_pressure = settings.hydrostatic == hydrostatic_model::particle_pressure;
    const auto wet = map_.wetness();

    target_.assign(n, none);
    advanced_.assign(n, 0);
    parallel_for_each(n, [&](std::size_t i) {
      // 1. Contact: the nearest paper particle within reach.
      std::uint32_t best = none;
      real best_d2 = reach2;
      for (const std::uint32_t k : ctx.boundary_neighbors.of(i)) {
        if (b.kinds[k] != boundary_kind::paper) continue;
        const real d2 = (x[i] - b.positions[k]).squaredNorm();
        if (d2 <= best_d2 && b.papers[k] < ctx.papers.size()) {
          best_d2 = d2;
          best = k;
        }
      }
      if (best == none) return;
      const paper_material& paper = ctx.papers[b.papers[best]];
      const fluid_material& liquid = ctx.materials[mat[i]];
      const real texture = paper.absorbency_at(x[i].x(), x[i].z());
      if (!(paper.capillary_radius > 0) || !(texture > 0)) return;  // a sealed sheet: no absorption, no deposition
      target_[i] = best;
      if (!(liquid.absorbable_fraction > 0)) return;
      const double phi = static_cast<double>(paper.porosity);
      if (settings.saturation && static_cast<double>(wet[map_.cell_of(x[i].x(), x[i].z())]) >= phi * static_cast<double>(paper.thickness))
        return;
      // 2. Penetration, Eq. 9-10 in the exact l^2 form.
      washburn_params w;
      w.radius = static_cast<double>(paper.capillary_radius);
      w.slip = static_cast<double>(paper.slip);
      w.contact_angle = static_cast<double>(paper.contact_angle);
      w.surface_tension = static_cast<double>(liquid.surface_tension);
      w.viscosity = static_cast<double>(liquid.dynamic_viscosity);
      const double rho0 = static_cast<double>(liquid.rest_density);
      if (use_pressure) w.extra_pressure = std::clamp(static_cast<double>(p[i]), 0.0, rho0 * g * column);
      const double rate = washburn_rate(w) * static_cast<double>(texture);
      const real l = advance_penetration(pen[i], rate, dt, l0);
      pen[i] = l;
      advanced_[i] = 1;
      // 3. Absorbed when phi A l reaches the absorbable volume f V (A = V^(2/3)).
      const double volume = static_cast<double>(m[i]) / rho0;
      const double area = std::cbrt(volume) * std::cbrt(volume);
      const double in_pores = phi * area * static_cast<double>(l);
      const double absorbable = static_cast<double>(liquid.absorbable_fraction) * volume;
      absorbed[i] = static_cast<real>(std::min(in_pores, absorbable));
      if (in_pores >= absorbable) {
        ctx.remove[i] = 1;
        advanced_[i] = 2;
      }
    });

    // Transfers onto the paper: serial in particle order (deterministic, no atomics).
    const std::size_t kp = f.pigment_count(), kb = std::min(kp, b.pigment_count);
    const double settle = 1.0 - std::exp(-static_cast<double>(settings.deposition_rate) * dt);
    for (std::size_t i = 0; i < n; ++i) {
      if (target_[i] == none) continue;
      ++stats_.contacts;
      stats_.absorbing += advanced_[i] != 0 ? 1 : 0;
      const bool gone = advanced_[i] == 2;  // absorbed by this policy in this sub-step
      if (!gone && !(settle > 0)) continue;
      weigh_paper(ctx, i);
      const auto c = f.concentration(i);
      const double mi = static_cast<double>(m[i]);
      for (std::size_t k = 0; k < kp; ++k) {
        const real before = c[k];
        const real after = gone ? real(0) : static_cast<real>(static_cast<double>(before) * (1.0 - settle));
        const double mass = mi * (static_cast<double>(before) - static_cast<double>(after));
        if (!(mass > 0)) continue;
        c[k] = after;
        map_.deposit_pigment(x[i].x(), x[i].z(), k, mass);
        for (std::size_t q = 0; k < kb && q < weights_.size(); ++q) {  // (a boundary built with fewer pigments: map only)
          real& d = b.deposited[static_cast<std::size_t>(paper_ids_[q]) * b.pigment_count + k];
          d = static_cast<real>(static_cast<double>(d) + mass * weights_[q]);
        }
        stats_.deposited_pigment += mass;
      }
      if (!gone) continue;
      const fluid_material& liquid = ctx.materials[mat[i]];
      const double volume = mi / static_cast<double>(liquid.rest_density);
      const double soaked = static_cast<double>(liquid.absorbable_fraction) * volume;
      const double residue = volume - soaked;
      map_.add_wetness(x[i].x(), x[i].z(), soaked);
      for (std::size_t q = 0; q < weights_.size(); ++q) {
        real& wk = b.wetness[paper_ids_[q]];
        wk = static_cast<real>(static_cast<double>(wk) + soaked * weights_[q]);
      }
      if (residue > 0) map_.deposit_residue(x[i].x(), x[i].z(), residue);
      ++stats_.absorbed;
      stats_.absorbed_volume += soaked;
      stats_.residue_volume += residue;
    }
  }

  /// Absorption adds no limit: the l^2 update is exact for any dt.
  template <class Ctx>
  [[nodiscard]] real max_dt(const Ctx&) const noexcept {
    return no_dt_limit;
  }

 private:
  static constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();

  // Sets the map over the (x, z) bounds of every paper particle, surface on top of the highest one.
  template <class Ctx>
  bool init_map(const Ctx& ctx) {
    const auto& b = ctx.boundary;
    vec3 lo = vec3::Constant(std::numeric_limits<real>::max()), hi = vec3::Constant(std::numeric_limits<real>::lowest());
    bool any = false;
    for (std::size_t k = 0; k < b.size(); ++k) {
      if (b.kinds[k] != boundary_kind::paper) continue;
      lo = lo.cwiseMin(b.positions[k]);
      hi = hi.cwiseMax(b.positions[k]);
      any = true;
    }
    if (!any) return false;
    const real half = real(0.5) * ctx.spacing;
    const real cell = settings.map_cell > 0 ? settings.map_cell : ctx.spacing;
    map_ = paper_map(paper_map_spec::covering(lo - vec3::Constant(half), hi + vec3::Constant(half), cell, hi.y() + half),
                     ctx.fluid.pigment_count());
    return true;
  }

  // Kernel weights (normalised to sum 1) of the paper particles around fluid particle i.
  template <class Ctx>
  void weigh_paper(const Ctx& ctx, std::size_t i) {
    const auto& b = ctx.boundary;
    const vec3 xi = ctx.fluid.positions()[i];
    paper_ids_.clear();
    weights_.clear();
    double sum = 0;
    for (const std::uint32_t k : ctx.boundary_neighbors.of(i)) {
      if (b.kinds[k] != boundary_kind::paper) continue;
      const double w = static_cast<double>(ctx.kernel.value((xi - b.positions[k]).norm()));
      if (!(w > 0)) continue;
      paper_ids_.push_back(k);
      weights_.push_back(w);
      sum += w;
    }
    if (!(sum > 0)) {  // the contact particle sits at the edge of the support: give it everything
      paper_ids_.assign(1, target_[i]);
      weights_.assign(1, 1.0);
      return;
    }
    for (double& w : weights_) w /= sum;
  }

  paper_map map_;
  absorption_statistics stats_;
  std::vector<std::uint32_t> target_, paper_ids_;
  std::vector<std::uint8_t> advanced_;
  std::vector<double> weights_;
};

static_assert(step_policy<lucas_washburn>);

}  // namespace absorption

PAINTSPH_NAMESPACE_END
