#pragma once
/// @file
/// paper_sheet: the state of the paper that absorption::lucas_washburn advances, per paper_map cell.
/// Penetration is a property of the paper, not of the liquid particle that happens to arrive on it
/// (DESIGN.md), so it lives here: liquid arriving on wet paper continues the front that is already there.
///
/// Per cell c (area A = cell edge^2; phi, T = porosity and thickness of the paper under it):
///  - wetness w_c (the map's wetness, m = volume / A): liquid that has left the fluid into the sheet;
///  - taken tau_c (m = volume / A): what the Washburn front has drawn in per area; the penetration is
///    l_c = max(tau_c, w_c) / phi (w_c is larger only when liquid was put into the map from outside). tau_c - w_c is liquid on its way:
///    drawn by the front from the particles standing on the cell but still in them (a particle is a discrete lump, the front a continuum);
///  - pending q_c (m^3): volume the front drew that no particle has been charged for yet;
///  - the capillary paper factor p_c = a_c (r^2 + 4 eps r) cos(theta) / (2 r), m (a_c = absorbency texture at
///    the cell centre), so that the capillary Washburn rate of a liquid is k = p_c gamma / mu;
///  - the wetting liquid's gamma/mu, kept as g_c = tau_c gamma/mu (mixed by volume when liquids meet).
///
/// Vertical intake (intake()): under a cell covered by standing liquid, d(l^2)/dt = cov k (Eq. 9 in its
/// exact l^2 form, washburn.hpp; cov = covered fraction of the cell, at most 1), l capped at T when
/// `saturation` is on; the volume phi (l_new - l) A is added to tau_c A and to the pending q_c, never more than
/// the absorbable liquid still standing over the cell. The policy charges pending volume to the particles
/// over the cell (take()), and a particle that has been charged its whole absorbable volume leaves the fluid:
/// deposit() puts that volume into the wetness of the cells under it.
///
/// Sideways wicking (wick()): capillary flow along the sheet from wet to dry cells, a conservative
/// nonlinear diffusion of the saturation s = tau / (phi T) on the cell grid (the liquid in the sheet, what
/// the fronts drew in: the wetness w, which counts only the liquid of particles that have left the fluid,
/// is bookkeeping of where they went and does not wick),
///     ds/dt = div(D s grad s),   D = alpha k_cap,   alpha = 1 / 0.8875^2 = 1.270,
/// with k_cap = p gamma / mu the capillary Washburn rate of the sheet. The factor s is the wetted share of the
/// thickness that conducts (Darcy flow through the wet part of the sheet). Its 1D solution from a saturated
/// edge is self-similar, x ~ sqrt(D t), and takes in 0.8875 phi T sqrt(D t) per unit edge length; alpha makes
/// that phi T sqrt(k_cap t), the Washburn sharp-front law x^2 = k_cap t for the same paper and liquid
/// (tests/absorption/paper_sheet_test.cpp checks it). A front in 2D grows like sqrt(t) while it is fed.
/// Faces between cells carry the flux h D_f s_f (s_a - s_b) (phi T)_f / c^2 per sub-cycle h, with the
/// harmonic mean of the two cells' p and of phi T (a sealed cell, p = 0, blocks it), s_f = (s_a + s_b) / 2,
/// gamma/mu of the donor cell. Explicit sub-cycles of h <= 0.9 c^2 / (4 D_max) keep it monotone (no cell
/// exceeds its neighbours' saturation, so s <= 1 stays true). A dry cell gets liquid only from a neighbour
/// wetter than `wet_threshold` (this cuts the exponentially thin tail of the explicit scheme, so the work
/// stays proportional to the wet cells). The cells are visited serially in a fixed order: deterministic,
/// no atomics; each face's flux is added to one cell and subtracted from the other, so liquid is conserved
/// to round-off (double).
///
/// Pigment carried by the wicking (backruns and blooms; Curtis et al. 1997, section 4.5): with a transport fraction
/// tau_p > 0, a face that carries the volume F (per area) out of its donor d also carries tau_p P_d,k F / tau_d of
/// every pigment k of the map's active layer (upwind: the loose pigment moves with the liquid that holds it). Water
/// added to a damp wash pushes the pigment under it outward, where it piles up at the edge of the new water's reach:
/// a pale centre with a dark, ragged rim. Conservative (each face's pigment is added to one cell and taken from the
/// other); never negative (a face carries at most a quarter of the donor's pigment per sub-cycle). Dried layers
/// (paper_map::seal_layer) do not move.
///
/// Cells without a paper particle under them neither absorb nor wick. The boundary particles' wetness
/// (boundary_set::wetness) is each paper particle's share of its cell: w_c A / (paper particles in c).

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "paintsph/absorption/paper_map.hpp"
#include "paintsph/absorption/washburn.hpp"
#include "paintsph/core/boundary_set.hpp"
#include "paintsph/core/materials.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace absorption {

/// A cell and its weight in a particle's footprint (weights of one footprint sum to 1).
struct cell_weight {
  std::size_t cell = 0;  ///< linear cell index (paper_map::index)
  double weight = 0;     ///< share of the footprint's area over the cell, in (0, 1]
};

/// The paper state per map cell: wetness, Washburn credit and penetration, lateral wicking (file comment).
class paper_sheet {
 public:
  /// 1 / (0.8875)^2: makes the wicking of a sheet from a saturated edge take in phi T sqrt(k t) (file comment).
  static constexpr double washburn_match = 1.2696;
  /// "No paper" marker of paper_index().
  static constexpr std::uint16_t no_paper = 0xFFFF;

  paper_sheet() = default;
  /// Sets the map over the (x, z) bounds of the paper particles of `b` (cell edge `cell`, m; surface on top
  /// of the highest paper particle + half a spacing, m) and each cell's paper from its highest paper
  /// particle. Returns false (and stays invalid) when `b` has no paper particle.
  bool init(const boundary_set& b, std::span<const paper_material> papers, real spacing, real cell, std::size_t pigments);

  /// False until init() found paper.
  [[nodiscard]] bool valid() const noexcept { return map_.valid(); }
  /// The pigment / residue / wetness map.
  [[nodiscard]] const paper_map& map() const noexcept { return map_; }
  /// Writable map.
  [[nodiscard]] paper_map& map() noexcept { return map_; }
  /// Index into the papers of cell c, or no_paper.
  [[nodiscard]] std::uint16_t paper_index(std::size_t c) const noexcept { return paper_[c]; }
  /// True when cell c has paper that absorbs (capillary radius and texture > 0).
  [[nodiscard]] bool absorbs(std::size_t c) const noexcept { return factor_[c] > 0; }
  /// Penetration of the front below cell c, m: max(tau_c, w_c) / phi (0 without paper; w_c counts liquid
  /// put into the map from outside the policy).
  [[nodiscard]] double penetration(std::size_t c) const noexcept;
  /// Volume per area the front of cell c has drawn in, tau_c, m.
  [[nodiscard]] double taken(std::size_t c) const noexcept { return taken_[c]; }
  /// Pending volume q_c of cell c (drawn by the front, not yet charged to a particle), m^3.
  [[nodiscard]] double pending(std::size_t c) const noexcept { return pending_[c]; }
  /// Capillary paper factor p_c of cell c, m (k_cap = p_c gamma / mu).
  [[nodiscard]] double paper_factor(std::size_t c) const noexcept { return factor_[c]; }
  /// Cells whose sheet holds liquid (tau > 0, or reached by wicking).
  [[nodiscard]] std::size_t wet_cells() const noexcept { return wet_list_.size(); }
  /// The cells of the footprint of a particle at (x, z) with square footprint of edge `side` (m), over
  /// absorbing cells only, weights summing to 1 (empty when none absorbs). Written into `out`.
  void footprint(real x, real z, real side, std::vector<cell_weight>& out) const;

  /// Advances the front of cell c over dt (s) under liquid `liquid` (gamma, mu and P_h used; the paper
  /// fields are the cell's), covered fraction `coverage` (clamped to [0, 1]) and standing absorbable
  /// volume `supply` (m^3, what the particles over it still have to give); l0 = start of a dry front (m).
  /// Returns the volume drawn in, m^3 (added to tau_c A and to the pending volume).
  double intake(std::size_t c, const washburn_params& liquid, double coverage, double supply, double dt, double l0, bool saturation);
  /// Charges up to `want` m^3 of cell c's pending volume (to a particle); returns what it got, m^3.
  double take(std::size_t c, double want) noexcept;
  /// Puts `volume` m^3 of liquid with gamma/mu = `gamma_over_mu` (m/s) into the sheet under cell c (its
  /// taken volume tau_c), e.g. a reservoir; it is not charged to any particle and not in the wetness.
  void add_taken(std::size_t c, double volume, double gamma_over_mu);
  /// Records the liquid of an absorbed particle in the wetness of `cells` (each entry's weight is the
  /// volume for that cell, m^3); the sheet's liquid tau was counted when the fronts drew it. `gamma_over_mu`
  /// (m/s) is the liquid's, kept for the interface (the mix follows tau).
  void deposit_volumes(std::span<const cell_weight> cells, double gamma_over_mu);
  /// Lateral wicking over dt (s) with the diffusivity scaled by `scale` (1 = matched to Washburn); at most
  /// `max_cycles` explicit sub-cycles (if more were needed the wicking lags). `transport` (in [0, 1]) is the share of
  /// the active layer's pigment that moves with the liquid (file comment; 0 = none, and nothing is touched). Returns
  /// the sub-cycles used.
  int wick(double dt, double scale, double wet_threshold, int max_cycles, double transport = 0);
  /// The paper dries: every cell's liquid goes into the air (wetness, fronts, pending volume and wicking all start
  /// again from dry paper). Returns the volume that left, m^3 (the map's total wetness before). The paper particles'
  /// wetness follows on the next sync_boundary(). Liquid still standing on the paper keeps what it was charged.
  double dry();
  /// The sheet dries from its surface: every wet cell loses `depth` m (volume / area) of the liquid that has left the
  /// fluid (its wetness, and the same from its taken volume), at most what it holds. Returns the volume that left, m^3.
  double evaporate(double depth);
  /// Writes each paper particle's share of its cell's wetness into b.wetness for the cells changed since
  /// the last call.
  void sync_boundary(boundary_set& b);
  /// Zeroes wetness, fronts and the map (the paper becomes dry and clean).
  void clear();

  /// Paper particles of cell c (boundary indices), for a deposit that has no kernel neighbour.
  [[nodiscard]] std::span<const std::uint32_t> papers_of(std::size_t c) const noexcept {
    return {cell_papers_.data() + cell_offsets_[c], cell_offsets_[c + 1] - cell_offsets_[c]};
  }

  /// Lists what this policy carries from one sub-step to the next, for save_state() and restore_state()
  /// (core/state_archive.hpp).
  template <class Archive>
  void state(Archive& a) {
    a(map_, props_, paper_, factor_, texture_, capacity_, taken_, pending_, mix_, delta_, mix_delta_, wet_, dirty_, wet_list_, dirty_list_,
      fresh_, cell_offsets_, cell_papers_, factor_max_);
  }

 private:
  struct paper_props {
    double radius = 0, slip = 0, angle = 0, porosity = 1, thickness = 1;
    static constexpr bool state_packed = true;  // five doubles, no padding: saved as its bytes
  };
  static_assert(sizeof(paper_props) == 5 * sizeof(double));
  void mark(std::size_t c);
  void make_wet(std::size_t c);

  paper_map map_;
  std::vector<paper_props> props_;
  std::vector<std::uint16_t> paper_;
  std::vector<double> factor_, texture_, capacity_, taken_, pending_, mix_, delta_, mix_delta_;
  std::vector<double> pigment_delta_;  // wicking transport's pigment change per cell and pigment (scratch, zero between calls)
  std::vector<std::uint8_t> wet_, dirty_;
  std::vector<std::size_t> wet_list_, dirty_list_, fresh_;
  std::vector<std::size_t> cell_offsets_;
  std::vector<std::uint32_t> cell_papers_;
  double factor_max_ = 0;
};

}  // namespace absorption

PAINTSPH_NAMESPACE_END
