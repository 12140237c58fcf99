#pragma once
/// @file
/// elasticity::clavet_springs: Clavet et al. 2005 springs with plasticity (the source of their
/// viscoelasticity), in the elasticity slot.
///
/// Each neighbour pair (i, j) within the support h carries a spring of rest length L. A spring is
/// created when the pair first comes within h, with L = the current distance (new_spring_rest = 0: the
/// shape at contact is the elastic memory) or L = new_spring_rest * h (Clavet uses h: the spring starts
/// slack and gains stiffness as plasticity shortens it). Each sub-step, at the predicted distance
/// r = |x*_j - x*_i| (x* = x + dt (v + dt a), as Clavet adjusts springs after prediction):
///   d = gamma L (tolerable deformation, gamma = yield_ratio)
///   r > L + d:  L += dt alpha (r - L - d)      (stretched past yield: plastic elongation)
///   r < L - d:  L -= dt alpha (L - d - r)      (compressed past yield: plastic shortening)
/// and the spring pulls/pushes with a_i = -(k/2)(1 - L/h)(L - r) r_hat_ij (r_hat_ij = (x*_j - x*_i)/r),
/// which is Clavet's displacement dt^2 k (1 - L/h)(L - r) r_hat shared half-half, divided by dt^2.
/// Springs are removed when L > h (Clavet) or when the pair is no longer within h (a simplification:
/// Clavet keeps springs of separated pairs until L > h, which gives stringier strands; keeping them
/// would need a second, spring-driven neighbour list).
///
/// State: springs are keyed by particle ids (particle_set::ids(), stable across reordering and
/// removal), owned by the lower id of the pair: a CSR table row_[id] .. row_[id + 1] of (partner id,
/// rest length), rebuilt every sub-step in parallel (gather form, deterministic).
/// Guard: pairs with r < 1e-6 h have no direction and exert no spring force (their spring is kept).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "paintsph/core/parallel.hpp"
#include "paintsph/core/storage.hpp"
#include "paintsph/core/validate.hpp"
#include "paintsph/policies.hpp"
#include "paintsph/pressure/clavet_relaxation.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace elasticity {

/// Clavet springs with plasticity between neighbour pairs.
class clavet_springs {
 public:
  static constexpr bool enabled = true;  ///< always runs
  /// Settings.
  struct settings_type {
    real stiffness = 100;          ///< k_spring, 1/s^2, in [0, 1e9]
    real yield_ratio = real(0.1);  ///< gamma: tolerable deformation as a fraction of L, dimensionless, in [0, 10]
    real plasticity = real(0.3);   ///< alpha: plastic flow rate, 1/s, in [0, 1e6]
    real new_spring_rest = 0;      ///< rest length of a new spring as a fraction of h, in [0, 1]; 0 = the pair's distance at creation
    real dt_factor = real(0.5);    ///< max_dt = dt_factor * 2 / sqrt(k S1 / 2), in (0, 10]
    /// Throws config_error when out of range.
    void validate() const {
      validate::in_range("clavet_springs.stiffness", stiffness, real(0), real(1e9));
      validate::in_range("clavet_springs.yield_ratio", yield_ratio, real(0), real(10));
      validate::in_range("clavet_springs.plasticity", plasticity, real(0), real(1e6));
      validate::in_range("clavet_springs.new_spring_rest", new_spring_rest, real(0), real(1));
      validate::in_range("clavet_springs.dt_factor", dt_factor, real(1e-4), real(10));
    }
  };
  settings_type settings;  ///< settings

  /// Updates rest lengths (plasticity), creates and removes springs, adds the spring accelerations.
  template <class Ctx>
  void apply(Ctx& ctx) {
    auto& f = ctx.fluid;
    const std::size_t n = f.size();
    const auto ids = f.ids();
    const auto x = f.positions();
    const auto v = f.velocities();
    const auto& nl = ctx.fluid_neighbors;
    const real h = ctx.kernel.support();
    const real dt = ctx.dt;
    const real r_min = real(1e-6) * h;
    const real gamma = settings.yield_ratio, alpha = settings.plasticity, ks = settings.stiffness;
    const real new_rest = settings.new_spring_rest * h;
    particle_id max_id = 0;
    for (const particle_id id : ids) max_id = std::max(max_id, id);

    reserve_growing(xp_, n);
    xp_.resize(n);
    parallel_for_each(n, [&](std::size_t i) { xp_[i] = x[i] + dt * (v[i] + dt * ctx.acceleration[i]); });
    // A: the new rest length of every owned pair slot (-1: no spring).
    reserve_growing(slot_rest_, nl.indices.size());
    slot_rest_.assign(nl.indices.size(), real(-1));
    parallel_for_each(n, [&](std::size_t i) {
      const std::uint32_t b = nl.offsets[i], e = nl.offsets[i + 1];
      for (std::uint32_t s = b; s < e; ++s) {
        const std::uint32_t j = nl.indices[s];
        if (!(ids[i] < ids[j])) continue;
        const real r = ctx.separation(xp_[j], xp_[i]).norm();
        if (!(r < h)) continue;
        real len = lookup(ids[i], ids[j]);
        if (len < 0) len = new_rest > 0 ? new_rest : r;
        const real d = gamma * len;
        if (r > len + d)
          len += dt * alpha * (r - len - d);
        else if (r < len - d)
          len -= dt * alpha * (len - d - r);
        if (len > h) continue;
        slot_rest_[s] = std::max(len, real(0));
      }
    });
    // B: spring accelerations (each particle reads its pairs' rest lengths, owned by either side).
    parallel_for_each(n, [&](std::size_t i) {
      vec3 acc = vec3::Zero();
      const std::uint32_t b = nl.offsets[i], e = nl.offsets[i + 1];
      for (std::uint32_t s = b; s < e; ++s) {
        const std::uint32_t j = nl.indices[s];
        real len = -1;
        if (ids[i] < ids[j]) {
          len = slot_rest_[s];
        } else {
          for (std::uint32_t t = nl.offsets[j]; t < nl.offsets[j + 1]; ++t)
            if (nl.indices[t] == i) {
              len = slot_rest_[t];
              break;
            }
        }
        if (len < 0) continue;
        const vec3 rij = ctx.separation(xp_[j], xp_[i]);
        const real r = rij.norm();
        if (r < r_min) continue;
        acc -= (real(0.5) * ks * (1 - len / h) * (len - r) / r) * rij;
      }
      ctx.acceleration[i] += acc;
    });
    // C: the new table, rows by owner id.
    const std::size_t rows = n == 0 ? 0 : static_cast<std::size_t>(max_id) + 1;
    reserve_growing(new_row_, rows + 1);
    new_row_.assign(rows + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
      std::uint32_t c = 0;
      for (std::uint32_t s = nl.offsets[i]; s < nl.offsets[i + 1]; ++s) c += slot_rest_[s] >= 0 ? 1u : 0u;
      new_row_[ids[i] + 1] = c;
    }
    for (std::size_t r = 0; r < rows; ++r) new_row_[r + 1] += new_row_[r];
    reserve_growing(new_partner_, new_row_[rows]);
    reserve_growing(new_rest_, new_row_[rows]);
    new_partner_.resize(new_row_[rows]);
    new_rest_.resize(new_row_[rows]);
    parallel_for_each(n, [&](std::size_t i) {
      std::uint32_t w = new_row_[ids[i]];
      for (std::uint32_t s = nl.offsets[i]; s < nl.offsets[i + 1]; ++s) {
        if (slot_rest_[s] < 0) continue;
        new_partner_[w] = ids[nl.indices[s]];
        new_rest_[w] = slot_rest_[s];
        ++w;
      }
    });
    row_.swap(new_row_);
    partner_.swap(new_partner_);
    rest_.swap(new_rest_);
  }

  /// dt_factor * 2 / sqrt(k S1 / 2), s (S1 = lattice sum of (1 - q)); no limit when k = 0.
  template <class Ctx>
  [[nodiscard]] real max_dt(const Ctx& ctx) const {
    const real s1 = pressure::clavet_prototype_sums(ctx.kernel.support(), ctx.spacing).s1;
    const real w2 = settings.stiffness * s1 / 2;
    if (!(w2 > 0)) return no_dt_limit;
    return settings.dt_factor * real(2) / std::sqrt(w2);
  }

  /// Number of springs after the last sub-step.
  [[nodiscard]] std::size_t spring_count() const noexcept { return rest_.size(); }
  /// Rest length of the spring between the particles with ids a and b, m; negative when there is none.
  [[nodiscard]] real rest_length(particle_id a, particle_id b) const noexcept { return a < b ? lookup(a, b) : lookup(b, a); }
  /// Removes every spring (the next sub-step creates new ones for the current neighbour pairs).
  void clear() noexcept {
    row_.clear();
    partner_.clear();
    rest_.clear();
  }

  /// Lists what this policy carries from one sub-step to the next, for save_state() and restore_state()
  /// (core/state_archive.hpp).
  template <class Archive>
  void state(Archive& a) {
    a(row_, partner_, rest_);
  }

 private:
  // Rest length of spring (owner, partner) with owner < partner, or -1.
  [[nodiscard]] real lookup(particle_id owner, particle_id partner) const noexcept {
    if (static_cast<std::size_t>(owner) + 1 >= row_.size()) return real(-1);
    for (std::uint32_t k = row_[owner]; k < row_[owner + 1]; ++k)
      if (partner_[k] == partner) return rest_[k];
    return real(-1);
  }

  std::vector<std::uint32_t> row_, new_row_;
  std::vector<particle_id> partner_, new_partner_;
  std::vector<real> rest_, new_rest_;
  std::vector<real> slot_rest_;
  std::vector<vec3> xp_;
};

static_assert(step_policy<clavet_springs>);

}  // namespace elasticity

PAINTSPH_NAMESPACE_END
