#pragma once
/// @file
/// Granulation: dense pigment settles into the valleys of the paper's grain (absorption::lucas_washburn,
/// settings pigment_density and granulation; docs/architecture.md, "Granulation and lifting").
///
/// The paper's surface height h(x, z) (paper_material::height, m, relative to the mean surface) is sampled at each
/// paper_map cell centre. A deposit of mass M of pigment k at (x, z) is shared over the cells of a tent of radius R
/// cells (`reach`) centred on (x, z), base weights b_c = (1 - |du|/R)(1 - |dv|/R) (du, dv = offsets of the cell
/// centre in cells; R = 1 is the map's cloud-in-cell), tilted towards low paper:
///     w_c = b_c exp(-g_k (h_c - h_mean) / h_s) / sum_c' (same),   g_k = strength max(0, (rho_k - rho_l) / rho_l),
/// with rho_k the pigment's density, rho_l the liquid's rest density and h_s the height scale (m). h_mean cancels in
/// the normalisation (the exponent is taken relative to its largest value, so no weight overflows). The weights sum
/// to 1 over the cells inside the map: the deposit conserves M to round-off, and it is deterministic (a fixed
/// visiting order, no randomness). A pigment with g_k = 0 (no denser than the liquid) is deposited by plain
/// cloud-in-cell (paper_map::deposit_pigment), as without granulation.
///
/// cold_press_height() makes a tileable grain (seeded noise) for scenes and tests.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "paintsph/absorption/paper_map.hpp"
#include "paintsph/absorption/paper_sheet.hpp"
#include "paintsph/core/materials.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace absorption {

/// Fills `paper.height` (and height_columns, height_cell) with a tileable cold-press-like grain of
/// `columns` x `columns` cells (in [2, 4096]) of edge `cell` (m, in [1e-6, 1]): white noise drawn from `seed`
/// (splitmix64, the same on every platform), smoothed by two periodic 3 x 3 box passes (bumps a few cells wide),
/// shifted to zero mean and scaled so that the largest |height| is `amplitude` (m, in [0, 1e-3]). Throws
/// config_error naming the argument when out of range.
void cold_press_height(paper_material& paper, std::size_t columns, real cell, real amplitude, std::uint64_t seed);

/// The granulation exponent g_k = strength max(0, (rho_pigment - rho_liquid) / rho_liquid), dimensionless (densities in
/// kg/m^3; 0 for a non-positive liquid density).
[[nodiscard]] inline double granulation_exponent(double strength, double pigment_density, double liquid_density) noexcept {
  if (!(liquid_density > 0) || !(strength > 0)) return 0;
  const double g = strength * (pigment_density - liquid_density) / liquid_density;
  return g > 0 ? g : 0;
}

/// The paper heights per map cell and the granulating deposit (file comment).
class granulation {
 public:
  /// Samples the paper height at each cell centre of `sheet`'s map (0 where the cell has no paper), m, unless
  /// already done for a map of this size.
  void prepare(const paper_sheet& sheet, std::span<const paper_material> papers);
  /// Height of cell c, m (after prepare()).
  [[nodiscard]] double height(std::size_t c) const noexcept { return heights_[c]; }
  /// Deposits `mass` kg of pigment k around world (x, z) with exponent `g` (>= 0; 0 = plain cloud-in-cell), height
  /// scale `height_scale` (m, > 0) and tent radius `reach` cells (>= 1). Conserves `mass` to round-off.
  void deposit(paper_map& map, real x, real z, std::size_t k, double mass, double g, double height_scale, int reach);

 private:
  struct tent_cell {
    std::size_t cell = 0;
    double weight = 0;  // base weight b_c, then times exp(exponent - largest)
  };
  std::vector<double> heights_;
  std::vector<tent_cell> cells_;
  std::vector<double> exponents_;  // -g h_c / h_s of cells_
};

}  // namespace absorption

PAINTSPH_NAMESPACE_END
