#pragma once
/// @file
/// pressure::extrapolated_wall_pressure: the pressure of wall particles extrapolated from the fluid next to them
/// (Adami, Hu & Adams 2012, "A generalized wall boundary condition for smoothed particle hydrodynamics"):
///
///   p_b = max(0, (sum_f p_f W_bf + g . sum_f rho_f (x_b - x_f) W_bf) / sum_f W_bf)
///
/// over the fluid particles f within the support of wall particle b, with g the gravity (m/s^2). The second term
/// is the hydrostatic rise of the pressure from the fluid to the wall, so a wall under a resting column carries
/// the pressure of its own depth. The wall then enters the symmetric pair term as a fluid particle would,
///
///   a_i -= rho0_i V_b (p_i / rho_i^2 + p_b / rho0_i^2) grad W(x_i - x_b),
///
/// which is a pair force between i and b with b's own pressure: unlike the mirrored wall (p_b = p_i), a particle's
/// push on the wall does not grow with the particle's own pressure alone, and the wall term no longer pumps energy
/// into a fluid at rest (bench/sweeps/column_depth_sweep, docs/architecture.md "Wall pressure").
///
/// The wall accelerations are not known to the solver: moving walls are treated as if at rest in this term.
/// Walls with no fluid neighbour carry no pressure and cost nothing.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "paintsph/core/error.hpp"
#include "paintsph/core/parallel.hpp"
#include "paintsph/core/storage.hpp"
#include "paintsph/core/vec.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace pressure {

/// How a pressure solver's walls push back (pcisph, wcsph, dfsph).
enum class wall_model {
  extrapolated,  ///< p_b extrapolated from the fluid plus the hydrostatic rise (Adami et al. 2012): a pair force
  mirrored,      ///< p_b = p_i, rho_b = rho0_i (the wall mirrors each particle's own pressure): not a pair force
  akinci,        ///< p_b = 0: the single term rho0_i V_b p_i / rho_i^2 grad W (Akinci et al. 2012); dfsph only
};

/// Throws config_error unless `w` is extrapolated or mirrored (the models of pcisph and wcsph); `field` names the setting.
inline void require_pressure_field_wall(const char* field, wall_model w) {
  if (w != wall_model::extrapolated && w != wall_model::mirrored)
    validate::reject(config_error(field, "wall_model::akinci", "wall_model::extrapolated or wall_model::mirrored (akinci is dfsph only)"));
}

/// Wall pressures extrapolated from the fluid (see the file comment). prepare() once per sub-step at the
/// positions and densities the solver reads; update() after every change of the fluid pressure.
class extrapolated_wall_pressure {
 public:
  /// Builds the wall -> fluid lists (the fluid -> wall lists transposed, in fluid order, so every sum is bitwise
  /// deterministic), their kernel weights and the hydrostatic term, at ctx's current positions and densities.
  template <class Ctx>
  void prepare(const Ctx& ctx) {
    const auto& b = ctx.boundary;
    const auto& lists = ctx.boundary_neighbors;
    const std::size_t n = ctx.fluid.size(), nb = b.size();
    const auto x = ctx.fluid.positions();
    const auto rho = ctx.fluid.densities();
    // The transpose has one result whatever the partition (each wall's fluid in ascending order), so the wall
    // range is cut into one part per worker: each part scans every pair in fluid order and keeps its own walls'.
    const std::size_t parts = std::clamp<std::size_t>(current_task_system().worker_count(), 1, 16);
    const auto part_of = [&](std::size_t t) { return std::pair{nb * t / parts, nb * (t + 1) / parts}; };
    const std::span<const std::uint32_t> pairs(lists.indices.data(), n > 0 ? lists.offsets[n] : 0);
    count_.resize(nb + 1);
    count_[0] = 0;
    parallel_for_each(
        parts,
        [&](std::size_t t) {
          const auto [k0, k1] = part_of(t);
          std::fill(count_.data() + k0 + 1, count_.data() + k1 + 1, 0);
          for (const std::uint32_t k : pairs)
            if (k >= k0 && k < k1) ++count_[k + 1];
        },
        1);
    active_.clear();
    reserve_growing(active_, nb);
    for (std::size_t k = 0; k < nb; ++k)
      if (count_[k + 1] > 0) active_.push_back(static_cast<std::uint32_t>(k));
    for (std::size_t k = 0; k < nb; ++k) count_[k + 1] += count_[k];
    reserve_growing(fluid_, count_[nb]);
    reserve_growing(weight_, count_[nb]);
    reserve_growing(hydrostatic_, active_.size());
    fluid_.resize(count_[nb]);
    weight_.resize(count_[nb]);
    fill_.resize(nb);
    weight_sum_.resize(nb);
    pressures_.resize(nb);
    parallel_for_each(
        parts,
        [&](std::size_t t) {
          const auto [k0, k1] = part_of(t);
          std::copy(count_.data() + k0, count_.data() + k1, fill_.data() + k0);
          std::fill(weight_sum_.data() + k0, weight_sum_.data() + k1, real(0));
          std::fill(pressures_.data() + k0, pressures_.data() + k1, real(0));
          for (std::size_t i = 0; i < n; ++i)
            for (std::uint32_t q = lists.offsets[i]; q < lists.offsets[i + 1]; ++q) {
              const std::uint32_t k = pairs[q];
              if (k < k0 || k >= k1) continue;
              const std::uint32_t slot = fill_[k]++;
              fluid_[slot] = static_cast<std::uint32_t>(i);
              weight_[slot] = ctx.kernel.value(ctx.separation(b.positions[k], x[i]).norm());
            }
        },
        1);
    hydrostatic_.resize(active_.size());
    parallel_for_each(active_.size(), [&](std::size_t a) {
      const std::uint32_t k = active_[a];
      real sw = 0;
      vec3 sr = vec3::Zero();
      for (std::uint32_t q = count_[k]; q < count_[k + 1]; ++q) {
        sw += weight_[q];
        sr += rho[fluid_[q]] * weight_[q] * ctx.separation(b.positions[k], x[fluid_[q]]);
      }
      weight_sum_[k] = sw;
      hydrostatic_[a] = sw > 0 ? ctx.gravity.dot(sr) / sw : real(0);
    });
  }

  /// Recomputes every wall pressure from the fluid pressures p (Pa, one per fluid particle); without
  /// `hydrostatic` the rise g . sum rho_f (x_b - x_f) W / sum W is left out (dfsph's divergence solve).
  void update(std::span<const real> p, bool hydrostatic = true) {
    parallel_for_each(active_.size(), [&](std::size_t a) {
      const std::uint32_t k = active_[a];
      real sp = 0;
      for (std::uint32_t q = count_[k]; q < count_[k + 1]; ++q) sp += weight_[q] * p[fluid_[q]];
      const real sw = weight_sum_[k];
      pressures_[k] = sw > 0 ? std::max(real(0), hydrostatic ? sp / sw + hydrostatic_[a] : sp / sw) : real(0);
    });
  }

  /// The wall pressures of the last update(), Pa, one per boundary particle (0 where no fluid is near).
  [[nodiscard]] std::span<const real> pressures() const noexcept { return pressures_; }
  /// sum_f W_bf of each boundary particle at prepare()'s positions, 1/m^3 (0 where no fluid is near).
  [[nodiscard]] std::span<const real> weight_sums() const noexcept { return weight_sum_; }

 private:
  std::vector<std::uint32_t> count_, fill_, fluid_, active_;
  std::vector<real> weight_, weight_sum_, hydrostatic_, pressures_;
};

}  // namespace pressure

PAINTSPH_NAMESPACE_END
