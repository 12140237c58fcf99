#pragma once
/// @file
/// paper_map: what liquid left on and in a horizontal sheet of paper (normal +y), on a 2D grid of cells
/// over the sheet's (x, z) plane. Renderers read it without copying.
///
/// Cell (iu, iv) covers x in [x0 + iu c, x0 + (iu+1) c), z in [z0 + iv c, z0 + (iv+1) c) (c = cell size,
/// (x0, z0) = origin); iu runs fastest. Three layers, each an areal density:
///   pigment  kg/m^2, K values per cell (cell-major: the K pigments of one cell are contiguous);
///   residue  m: height of the binder left on the surface (unabsorbable volume / cell area);
///   wetness  m: liquid absorbed into the sheet below the cell (volume / cell area).
/// Totals are value * cell_area summed over cells (total_pigment(), total_residue_volume(), ...).
/// The wetness is kept in double (cell_wetness(), the value absorption and wicking update, so that the
/// many small transfers between cells conserve the liquid to double round-off); wetness() is its view in
/// the library scalar, refreshed on every change.
///
/// Deposits use cloud-in-cell weights over the four nearest cell centres (sum 1), so they are smooth and
/// conserve exactly what is put in; points outside the map are clamped onto its border cells.
///
/// Glazing: seal_layer() turns the pigment deposited so far into a dried layer (fixed by its binder) under the pigment
/// deposited after it. pigment() is always the active, topmost layer (the one deposits, lifting and wicking transport
/// act on); dried_layer(0) lies just under it, dried_layer(dried_layers() - 1) at the bottom. A renderer composites
/// them top first with Kubelka-Munk (render/kubelka_munk.hpp): a glaze, not a mix. total_pigment() counts every layer.

#include <cstddef>
#include <span>
#include <vector>

#include "paintsph/core/vec.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace absorption {

/// Placement and resolution of a paper_map.
struct paper_map_spec {
  vec2 origin = vec2::Zero();  ///< (x, z) of the lower corner of cell (0, 0), m (finite)
  real cell = real(1e-3);      ///< cell edge, m, in [1e-7, 1]
  int columns = 0;             ///< cells along x, in [1, 16384]
  int rows = 0;                ///< cells along z, in [1, 16384]
  real surface_y = 0;          ///< height of the sheet's top surface, m (finite); residue heights are above it

  /// Throws config_error naming the field for any value out of range.
  void validate() const;
  /// The spec whose cells cover [lo, hi] in x and z (lo.y() ignored), m; surface at surface_y. Throws config_error
  /// for a cell outside [1e-7, 1] m, a non-finite corner, or more than 16384 cells on an axis.
  [[nodiscard]] static paper_map_spec covering(const vec3& lo, const vec3& hi, real cell, real surface_y);

  /// Lists the members for save_state() (the struct has padding, which is not saved).
  template <class Archive>
  void state(Archive& a) {
    a(origin, cell, columns, rows, surface_y);
  }
};

/// Pigment, residue and wetness over a sheet. See the file comment for the layout and units.
class paper_map {
 public:
  paper_map() = default;
  /// Most pigment layers a map holds (the builder's limit on pigments per particle).
  static constexpr std::size_t max_pigments = 64;
  /// Most dried layers seal_layer() keeps under the active one.
  static constexpr std::size_t max_dried_layers = 16;
  /// A zeroed map with `pigments` pigment layers, in [0, max_pigments] (validates the spec and the count).
  paper_map(const paper_map_spec& spec, std::size_t pigments);

  /// Placement and resolution.
  [[nodiscard]] const paper_map_spec& spec() const noexcept { return spec_; }
  /// False for a default-constructed map (no paper in the scene yet).
  [[nodiscard]] bool valid() const noexcept { return spec_.columns > 0; }
  /// Cells along x.
  [[nodiscard]] int columns() const noexcept { return spec_.columns; }
  /// Cells along z.
  [[nodiscard]] int rows() const noexcept { return spec_.rows; }
  /// Cell edge, m.
  [[nodiscard]] real cell_size() const noexcept { return spec_.cell; }
  /// Cell area, m^2.
  [[nodiscard]] real cell_area() const noexcept { return spec_.cell * spec_.cell; }
  /// (x, z) of the lower corner of cell (0, 0), m.
  [[nodiscard]] const vec2& origin() const noexcept { return spec_.origin; }
  /// Number of pigments K.
  [[nodiscard]] std::size_t pigment_count() const noexcept { return pigments_; }
  /// Number of cells.
  [[nodiscard]] std::size_t cell_count() const noexcept { return wetness_.size(); }
  /// Linear index of cell (iu, iv) (no bounds check).
  [[nodiscard]] std::size_t index(int iu, int iv) const noexcept {
    return static_cast<std::size_t>(iv) * static_cast<std::size_t>(spec_.columns) + static_cast<std::size_t>(iu);
  }
  /// The cell holding world (x, z), clamped into the map.
  [[nodiscard]] std::size_t cell_of(real x, real z) const noexcept;

  /// Pigment areal density, kg/m^2, cell_count() * K values (cell-major), zero copy: the library scalar's view of
  /// the double the map accumulates in (cell_pigment()), so that deposits conserve pigment in the float build too.
  [[nodiscard]] std::span<const real> pigment() const noexcept { return pigment_; }
  /// Binder residue height above the surface, m, one per cell, zero copy.
  [[nodiscard]] std::span<const real> residue() const noexcept { return residue_; }
  /// Absorbed liquid per area, m (volume / area), one per cell, zero copy.
  [[nodiscard]] std::span<const real> wetness() const noexcept { return wetness_; }

  /// Pigment areal density of pigment k in cell c, kg/m^2, in double (the value pigment() shows).
  [[nodiscard]] double cell_pigment(std::size_t c, std::size_t k) const noexcept { return pigment_exact_[c * pigments_ + k]; }
  /// Adds `mass` kg of pigment k around world (x, z) (cloud-in-cell).
  void deposit_pigment(real x, real z, std::size_t k, double mass) noexcept;
  /// Adds `per_area` kg/m^2 of pigment k to cell c (negative to take it away; no bounds check).
  void add_cell_pigment(std::size_t c, std::size_t k, double per_area) noexcept {
    const std::size_t q = c * pigments_ + k;
    pigment_exact_[q] += per_area;
    pigment_[q] = static_cast<real>(pigment_exact_[q]);
  }
  /// Adds `volume` m^3 of binder residue around (x, z).
  void deposit_residue(real x, real z, double volume) noexcept;
  /// Adds `volume` m^3 of absorbed liquid around (x, z) (cloud-in-cell).
  void add_wetness(real x, real z, double volume) noexcept;
  /// Absorbed liquid per area of cell c, m, in double (the value wetness() shows).
  [[nodiscard]] double cell_wetness(std::size_t c) const noexcept { return wetness_exact_[c]; }
  /// Adds `per_area` m (volume / cell area) of absorbed liquid to cell c (no bounds check).
  void add_cell_wetness(std::size_t c, double per_area) noexcept {
    wetness_exact_[c] += per_area;
    wetness_[c] = static_cast<real>(wetness_exact_[c]);
  }
  /// Zeroes every layer and removes the dried ones.
  void clear() noexcept;

  /// Seals the active pigment layer: it becomes dried_layer(0) (the earlier dried layers move one down) and the active
  /// layer starts empty. Costs one copy of the pigment layer (cell_count() * K values). Throws config_error (and
  /// changes nothing) when max_dried_layers are already sealed.
  void seal_layer();
  /// Number of dried layers under the active one, in [0, max_dried_layers].
  [[nodiscard]] std::size_t dried_layers() const noexcept { return dried_count_; }
  /// Dried layer `i` (0 = just under the active layer), kg/m^2, laid out as pigment(), zero copy; empty when i >= dried_layers().
  [[nodiscard]] std::span<const real> dried_layer(std::size_t i) const noexcept;
  /// Pigment k of dried layer `i` in cell c, kg/m^2, in double (no bounds check).
  [[nodiscard]] double dried_pigment(std::size_t i, std::size_t c, std::size_t k) const noexcept {
    return dried_exact_[(dried_count_ - 1 - i) * pigment_exact_.size() + c * pigments_ + k];
  }

  /// Total pigment k on the map, every layer, kg (summed in double).
  [[nodiscard]] double total_pigment(std::size_t k) const noexcept;
  /// Pigment k in the active layer only, kg (summed in double).
  [[nodiscard]] double active_pigment(std::size_t k) const noexcept;
  /// Total residue volume, m^3.
  [[nodiscard]] double total_residue_volume() const noexcept;
  /// Total absorbed liquid volume, m^3.
  [[nodiscard]] double total_wetness_volume() const noexcept;

  /// Lists the map's contents (its spec is configuration), for save_state() and restore_state()
  /// (core/state_archive.hpp).
  template <class Archive>
  void state(Archive& a) {
    a(spec_, pigments_, pigment_, pigment_exact_, residue_, wetness_, wetness_exact_, dried_count_, dried_, dried_exact_);
  }

 private:
  template <class Add>
  void cloud_in_cell(real x, real z, Add&& add) const noexcept;
  // Cloud-in-cell of `amount` around (x, z): add(cell, amount per area times the cell's weight) for each cell.
  template <class Add>
  void spread(real x, real z, double amount, Add&& add) noexcept;

  paper_map_spec spec_;
  std::size_t pigments_ = 0;
  std::vector<real> pigment_, residue_, wetness_;
  std::vector<double> pigment_exact_, wetness_exact_;
  // Dried layers, bottom (the first sealed) first, each laid out as pigment_: the value and its double.
  std::size_t dried_count_ = 0;
  std::vector<real> dried_;
  std::vector<double> dried_exact_;
};

}  // namespace absorption

PAINTSPH_NAMESPACE_END
