#pragma once
/// @file
/// absorption::evaporation_pass: drying. Solvent leaves the free surface of the liquid into the air at the
/// material's evaporation rate E (per-material parameter "evaporation_rate", m/s: the speed at which a flat film's
/// surface falls), and the liquid at a pinned contact line is replenished from inside the drop, which carries
/// pigment outward: the flow behind edge darkening and the coffee ring (Deegan et al. 1997, "Capillary flow as the
/// cause of ring stains from dried liquid drops").
///
/// Per sub-step, for each particle i of an evaporating material:
///
///   g_i     = sum_j V_j grad W_ij + sum_b V_b grad W_ib      (V = m / rho: the gradient of the liquid's fill, walls
///             counted as filled; about 0 inside the liquid)
///   dV_i    = E dt V_i |g_i| / c   (with no fluid neighbour: E dt 2.42 V_i^(2/3), half a sphere's area)
///
/// |g| is the SPH surface delta (as in continuum surface force models): summed over the particles, V |g| / c is the
/// area of the free surface, so a flat film loses E A per second whatever the spacing, and a drop's edge, where the
/// liquid is missing on two sides, more per particle. c (`surface_sum`) is what the discrete delta sums to across
/// a settled SPH free surface, s sum_l |g_l| down a column of particles: 0.70-0.76 measured for the cubic spline
/// with h = 2 s at three spacings (tests/absorption/evaporation_test.cpp; the continuous delta's 1 would dry a film
/// 30% slowly, and a cubic lattice's 0.51 dried it 40% fast: a settled surface is looser than a lattice). The second term keeps a lone
/// particle or a small cluster, whose gradient cancels, drying by its own surface.
///
/// A particle touching a boundary particle (within `contact_distance` spacings) is pinned: it draws the volume it
/// loses from its neighbours j of the same material that are less exposed (|g_j| < |g_i|), in proportion to
/// W_ij (|g_i| - |g_j|), each donor giving at most `max_draw` of its mass per sub-step. The drawn liquid brings
/// the donor's pigment; evaporation takes solvent only, so a particle's pigment stays and its concentration rises.
/// Every sum is a gather (each particle writes its own entries), so the pass is deterministic for any thread count.
///
/// A particle whose solvent falls under `remove_fraction` of the nominal particle mass rho0 s^3 has dried: it is
/// removed, its pigment is deposited on the paper map where it stands, and its binder (the share 1 -
/// absorbable_fraction of the nominal mass) is left as residue. The volume that went into the air is counted in
/// absorption_statistics::evaporated_volume, so fluid volume + absorbed + residue + evaporated is conserved.
///
/// Costs nothing when no material sets an evaporation rate.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "paintsph/core/error.hpp"
#include "paintsph/core/materials.hpp"
#include "paintsph/core/parallel.hpp"
#include "paintsph/core/storage.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace absorption {

/// Settings of drying (see the file comment); a part of lucas_washburn::settings_type.
struct evaporation_settings {
  real surface_sum = real(0.72);      ///< c: the surface delta summed across a settled free surface (file comment), in [0.05, 5]
  real contact_distance = real(1);    ///< a particle within this many spacings of a boundary particle is pinned, in [0, 4]
  real max_draw = real(0.25);         ///< most of a donor's mass (after its own loss) drawn per sub-step, in [0, 1] (0: no refill)
  real remove_fraction = real(0.05);  ///< solvent left (share of rho0 s^3) at which a particle has dried, in [1e-4, 0.9]

  /// Throws config_error naming the field for any value out of range.
  void validate() const {
    validate::in_range("absorption.evaporation.surface_sum", surface_sum, real(0.05), real(5));
    validate::in_range("absorption.evaporation.contact_distance", contact_distance, real(0), real(4));
    validate::in_range("absorption.evaporation.max_draw", max_draw, real(0), real(1));
    validate::in_range("absorption.evaporation.remove_fraction", remove_fraction, real(1e-4), real(0.9));
  }
};

/// The per-material parameter that sets the evaporation rate E, m/s (0 = the material does not dry).
inline constexpr material_parameter_spec evaporation_rate_parameter{"evaporation_rate", 0, 0, real(0.01), "m/s"};

/// One sub-step of drying (see the file comment). Holds only scratch.
class evaporation_pass {
 public:
  /// Evaporation rate of each material, m/s, read from `materials`; false when none dries (the pass is skipped).
  bool prepare(std::span<const fluid_material> materials) {
    rates_.resize(materials.size());
    bool any = false;
    for (std::size_t k = 0; k < materials.size(); ++k) {
      rates_[k] = materials[k].parameter(evaporation_rate_parameter.name, 0);
      any = any || rates_[k] > 0;
    }
    return any;
  }

  /// Marks a particle that has left the fluid in this sub-step (absorbed or dried), in `state` of apply().
  static constexpr std::uint8_t gone = 2;

  /// Dries ctx's fluid for one sub-step. Particles with `state[i] == gone` (absorbed) are left alone. A particle
  /// that dries gets `state[i] = gone`, `residue[i]` = its binder volume (m^3) and ctx.remove[i] = 1; its pigment
  /// (concentration times mass) is left for the caller to deposit. Returns the volume that went into the air, m^3,
  /// and adds the number of dried particles to `dried`.
  template <class Ctx>
  double apply(Ctx& ctx, const evaporation_settings& s, std::span<std::uint8_t> state, std::span<double> residue, std::size_t& dried) {
    auto& f = ctx.fluid;
    const auto& b = ctx.boundary;
    const std::size_t n = f.size(), kp = f.pigment_count();
    const auto x = f.positions();
    const auto m = f.masses();
    const auto rho = f.densities();
    const auto mat = f.materials();
    const real sp = ctx.spacing, dt = ctx.dt;
    const real reach2 = s.contact_distance * sp * s.contact_distance * sp;
    const real nominal = sp * sp * sp;  // V of a particle on the lattice, m^3
    const real inv_c = 1 / s.surface_sum;
    skip_.assign(state.begin(), state.end());
    const auto dries = [&](std::size_t i) { return rates_[mat[i]] > 0 && skip_[i] != gone; };
    // The binder's mass in a particle of material k (the share 1 - absorbable_fraction of rho0 s^3), kg.
    const auto binder_of = [&](const fluid_material& liquid) { return (1 - liquid.absorbable_fraction) * liquid.rest_density * nominal; };

    reserve_growing(exposure_, n);
    reserve_growing(loss_, n);
    reserve_growing(demand_, n);
    reserve_growing(norm_, n);
    reserve_growing(scale_, n);
    reserve_growing(pinned_, n);
    exposure_.resize(n);
    loss_.resize(n);
    demand_.resize(n);
    norm_.resize(n);
    scale_.resize(n);
    pinned_.resize(n);
    // 1. Exposure, loss (volume, m^3) and, for pinned particles, the sum of the donor weights.
    parallel_for_each(n, [&](std::size_t i) {
      const real vi = m[i] / rho[i];
      vec3 g = vec3::Zero();
      for (const std::uint32_t j : ctx.fluid_neighbors.of(i)) {
        const vec3 d = ctx.separation(x[i], x[j]);
        const real vj = m[j] / rho[j];
        g += vj * ctx.kernel.gradient(d);
      }
      bool pinned = false;
      for (const std::uint32_t k : ctx.boundary_neighbors.of(i)) {
        const vec3 d = ctx.separation(x[i], b.positions[k]);
        g += b.volumes[k] * ctx.kernel.gradient(d);
        pinned = pinned || d.squaredNorm() <= reach2;
      }
      exposure_[i] = g.norm();
      loss_[i] = 0;
      demand_[i] = 0;
      pinned_[i] = pinned ? 1 : 0;
      norm_[i] = pinned ? real(-1) : real(0);  // (-1: pinned, weights summed in pass 2)
      if (!dries(i)) return;
      const fluid_material& liquid = ctx.materials[mat[i]];
      const real solvent = std::max(real(0), m[i] - binder_of(liquid)) / liquid.rest_density;
      // A particle with no liquid around is a droplet drying by its own surface (SPH walls let a lone particle sink
      // until its density is rho0, where the walls fill its gradient).
      const real surface = ctx.fluid_neighbors.of(i).empty() ? real(2.418) * std::cbrt(vi * vi) : vi * exposure_[i] * inv_c;
      loss_[i] = std::min(solvent, rates_[mat[i]] * surface * dt);
      // A pinned particle draws what it loses and refills what it has given (up to the nominal volume).
      demand_[i] = pinned ? loss_[i] + std::max(real(0), nominal - m[i] / liquid.rest_density) : real(0);
    });
    // Donor weight of j for receiver i (both sides compute it from the same numbers, so the sums match).
    const auto weight = [&](std::size_t i, std::size_t j) {
      if (mat[i] != mat[j] || !dries(j) || !(exposure_[j] < exposure_[i])) return real(0);
      return ctx.kernel.value(ctx.separation(x[i], x[j]).norm()) * (exposure_[i] - exposure_[j]);
    };
    const bool draws = s.max_draw > 0;
    // 2. Receivers: the sum of their donors' weights.
    if (draws)
      parallel_for_each(n, [&](std::size_t i) {
        if (norm_[i] >= 0 || !(demand_[i] > 0)) {
          norm_[i] = 0;
          return;
        }
        real sum = 0;
        for (const std::uint32_t j : ctx.fluid_neighbors.of(i)) sum += weight(i, j);
        norm_[i] = sum;
      });
    // 3. Donors: what is asked of them, and the share of it they give (at most max_draw of their mass).
    if (draws)
      parallel_for_each(n, [&](std::size_t j) {
        scale_[j] = 0;
        if (!dries(j)) return;
        real asked = 0;
        for (const std::uint32_t i : ctx.fluid_neighbors.of(j))
          if (norm_[i] > 0) asked += demand_[i] * weight(i, j) / norm_[i];
        const real can = s.max_draw * std::max(real(0), m[j] / ctx.materials[mat[j]].rest_density - loss_[j]);  // (mass stays >= 0)
        scale_[j] = asked > can ? can / asked : real(1);
      });
    // 4. New masses and pigment: each particle from its own loss, what it draws and what it gives.
    reserve_growing(update_, n * (kp + 1));
    update_.resize(n * (kp + 1));
    parallel_for_each(n, [&](std::size_t i) {
      double* out = update_.data() + i * (kp + 1);
      const real rho0 = ctx.materials[mat[i]].rest_density;
      const auto ci = f.concentration(i);
      double mass = static_cast<double>(m[i]) - static_cast<double>(rho0 * loss_[i]);
      for (std::size_t k = 0; k < kp; ++k) out[k + 1] = static_cast<double>(ci[k]) * static_cast<double>(m[i]);
      if (draws && dries(i)) {
        if (norm_[i] > 0)
          for (const std::uint32_t j : ctx.fluid_neighbors.of(i)) {
            const real w = weight(i, j);
            if (!(w > 0)) continue;
            const auto dm = static_cast<double>(rho0 * demand_[i] * w / norm_[i] * scale_[j]);
            mass += dm;
            const auto cj = f.concentration(j);
            for (std::size_t k = 0; k < kp; ++k) out[k + 1] += static_cast<double>(cj[k]) * dm;
          }
        for (const std::uint32_t r : ctx.fluid_neighbors.of(i))
          if (norm_[r] > 0) {
            const auto dm = static_cast<double>(rho0 * demand_[r] * weight(r, i) / norm_[r] * scale_[i]);
            mass -= dm;
            for (std::size_t k = 0; k < kp; ++k) out[k + 1] -= static_cast<double>(ci[k]) * dm;
          }
      }
      out[0] = mass;
    });
    // 5. Write back (serial: the volume into the air is summed in particle order) and take out what has dried.
    double into_air = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!dries(i)) continue;
      const fluid_material& liquid = ctx.materials[mat[i]];
      const double* in = update_.data() + i * (kp + 1);
      const auto mass = static_cast<real>(std::max(in[0], 0.0));
      into_air += static_cast<double>(loss_[i]);
      const auto ci = f.concentration(i);
      // Over the stored (rounded) mass, so that mass x concentration keeps the pigment: over the exact one, the
      // float rounding of every mass update moved every pigment of the particle the same way (a drying drop's
      // pigment drifted 1.1e-5 over 2 s in the float build, 7e-15 in the double one).
      for (std::size_t k = 0; k < kp; ++k)
        ci[k] = mass > 0 ? static_cast<real>(std::max(in[k + 1], 0.0) / static_cast<double>(mass)) : real(0);
      m[i] = mass;
      if (mass - binder_of(liquid) >= s.remove_fraction * liquid.rest_density * nominal) continue;
      state[i] = gone;
      ctx.remove[i] = 1;
      ++dried;
    }
    // 6. What has dried. Off the paper, its pigment and what is left of it stay in the liquid: they go to its
    //    neighbours of the same material (by kernel weight; serial in particle order). On the paper, or with no
    //    liquid around, the solvent left goes into the air, the binder stays as residue and the pigment is
    //    deposited by the caller (concentration times mass).
    const auto share_of = [&](std::size_t i, std::size_t j) {
      return mat[j] == mat[i] && state[j] != gone ? ctx.kernel.value(ctx.separation(x[i], x[j]).norm()) : real(0);
    };
    for (std::size_t i = 0; i < n; ++i) {
      if (state[i] != gone || rates_[mat[i]] <= 0 || skip_[i] == gone) continue;
      const fluid_material& liquid = ctx.materials[mat[i]];
      real sum = 0;
      if (pinned_[i] == 0)
        for (const std::uint32_t j : ctx.fluid_neighbors.of(i)) sum += share_of(i, j);
      if (!(sum > 0)) {
        const real binder = binder_of(liquid);
        into_air += static_cast<double>(std::max(m[i] - binder, real(0)) / liquid.rest_density);
        residue[i] = static_cast<double>(std::min(m[i], binder) / liquid.rest_density);
        continue;
      }
      const auto ci = f.concentration(i);
      for (const std::uint32_t j : ctx.fluid_neighbors.of(i)) {
        const real share = share_of(i, j) / sum;
        if (!(share > 0)) continue;
        const auto cj = f.concentration(j);
        const double mj = static_cast<double>(m[j]), dm = static_cast<double>(share * m[i]);
        const auto merged = static_cast<real>(mj + dm);  // the concentration is over this stored mass, as above
        if (!(merged > 0)) continue;                     // nothing to mix (both massless)
        for (std::size_t k = 0; k < kp; ++k)
          cj[k] = static_cast<real>((static_cast<double>(cj[k]) * mj + static_cast<double>(ci[k]) * dm) / static_cast<double>(merged));
        m[j] = merged;
      }
      for (std::size_t k = 0; k < kp; ++k) ci[k] = 0;
      m[i] = 0;
    }
    return into_air;
  }

 private:
  std::vector<real> rates_, exposure_, loss_, demand_, norm_, scale_;
  std::vector<double> update_;
  std::vector<std::uint8_t> pinned_, skip_;
};

}  // namespace absorption

PAINTSPH_NAMESPACE_END
