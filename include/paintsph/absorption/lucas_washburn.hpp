#pragma once
/// @file
/// absorption::lucas_washburn: liquid soaks into paper (Lee et al. 2013, §4.3, Eq. 9-10), spreads sideways
/// inside the sheet, and leaves its pigment on the surface (§5.2).
///
/// The penetration belongs to the paper (paper_sheet.hpp): each paper_map cell keeps its Washburn front
/// l_c, its wetness and a volume credit. Liquid arriving on wet paper continues the front that is there, so
/// a standing puddle of depth H soaks in as one body: the volume per area the sheet has taken in by time t
/// is phi l(t), l^2 = l0^2 + k t (k = d(l^2)/dt of Eq. 9), whatever the particle spacing, and the puddle is
/// gone when phi l = f H (t = (f H / phi)^2 / k: N^2 for N layers).
///
/// Per sub-step, after integration (step_context.hpp):
///  1. Standing liquid. A liquid particle stands on the sheet when its absorbable_fraction f > 0, the map
///     cell under its centre holds absorbing paper, and its centre is less than `reach_height` spacings above
///     the sheet's surface (the map's surface_y; the default 2 reaches the second layer of a puddle, which keeps
///     the front fed while the bottom layer's place is refilled; a particle already charged stays standing
///     up to 2 spacings higher). Its footprint is a square of edge
///     footprint * V^(1/3) (V = m / rho0) centred on it, shared over the cells it overlaps
///     (weights = area shares).
///  2. Front. Every cell under a footprint advances its front by Eq. 9 in the exact l^2 form (washburn.hpp),
///     l^2 += cov k dt with k = (P_h + P_c)(r_c^2 + 4 eps r_c)/(4 mu) * absorbency (texture at the cell
///     centre) and cov the wetted fraction of the cell, at most 1: each standing particle wets its whole
///     footprint (footprint^2 V^(2/3), shared by the footprint weights, over the cell area), because the
///     liquid of a layer thinner than a particle is a film between the particles, not islands of their size
///     (with the particles' own areas, the last partial layer of a puddle, spread thin, drew up to 5% slowly;
///     docs/validation.md). The volume it draws, phi (l_new - l) A_cell, is
///     capped by the liquid standing over it (the footprints' shares of the absorbable volume the particles
///     still hold). gamma and mu
///     are those of the standing liquid (footprint-weighted when liquids mix); P_c = 2 gamma cos(theta)/r_c;
///     P_h is the largest SPH pressure of the standing particles over the cell, clamped to
///     [0, rho0 |g| max_column] (or 0 with hydrostatic = none). A dry cell starts at l0 =
///     initial_penetration (Eq. 9 is singular at l = 0). The drawn volume is added to the cell's taken
///     volume (l = taken / phi) and to its pending volume; with `saturation` l stops at the sheet's thickness.
///     The footprint (`footprint` particle sizes wide, 2 by default) smooths the particle-scale unevenness
///     of the standing liquid over neighbouring cells.
///  3. Absorption. Over each cell, the bottom layer of the liquid standing there (the particles whose centre
///     is within half a spacing of the lowest one over the cell) shares the cell's pending volume in
///     proportion to what each still holds there (footprint weight times f V minus its charge), and no
///     particle takes more from a cell than its weight there times what it still holds. A layer therefore
///     drains evenly and leaves together; the particles above are charged once it has gone. (Charging the
///     lowest particle first, as before, let it take its neighbours' share of every cell it overlapped: the
///     particles left one by one, the others spread into the gaps and covered less, and a puddle soaked in
///     15-30% late.)
///     absorbed_volumes() keeps each particle's running charge. A particle charged its whole absorbable
///     volume f V (to within 8 ulps of the library scalar it is stored in) is absorbed (flagged in ctx.remove): f V goes into the wetness
///     of its footprint's cells, (1 - f) V of binder stays on the surface as residue (the map's residue height, cloud-in-cell) and all its
///     pigment m c_k stays on the surface (boundary_set::deposited of the paper particles around it, kernel-weighted, and the map's
///     pigment). The sheet's liquid plus the charges of the particles still standing is the volume the fronts drew in, phi l(t) per area
///     whatever the spacing; the particles leave the fluid whole, up to one particle per place behind the front.
///  4. Sideways wicking. Inside the sheet the liquid spreads from wet to dry cells by the capillary law of the
///     same paper and liquid (paper_sheet::wick: nonlinear diffusion of the saturation, matched to the
///     Washburn front x^2 = k_cap t), conservative, in explicit sub-cycles; `wicking` scales it (0 = off).
///     With `wick_transport` > 0 it carries that share of the deposited pigment of the active layer with it: water
///     reaching a damp wash pushes its pigment outward into a dark rim (backruns, blooms). With `paper_drying_rate`
///     > 0 the soaked-in liquid then leaves the sheet's surface into the air (paper_sheet::evaporate): a wash dries
///     from wet to damp.
///     boundary_set::wetness of a paper particle is its share of its cell's wetness.
///  5. Contact deposition (§5.2: paper takes on pigment density where liquid touches it). A particle whose
///     nearest paper boundary particle (from ctx.boundary_neighbors) within contact_distance * spacing
///     belongs to an absorbing sheet (r_c > 0, absorbency > 0 at the particle) settles the fraction
///     1 - exp(-deposition_rate dt) of each of its pigments onto the paper every sub-step. With granulation on
///     (pigment_density set, granulation > 0) a pigment denser than the liquid is shared over a few map cells with
///     weights that favour the valleys of the paper's height texture (granulation.hpp); otherwise cloud-in-cell.
///  6. Lifting (lift_rate > 0, before step 5): a particle in contact (the same test as step 5) takes back the fraction
///     1 - exp(-lift_rate dt) of the pigment lying on the map under its own square footprint (edge V^(1/3)) into its
///     concentration, and the same mass from boundary_set::deposited of the paper particles around it (kernel
///     neighbours, in proportion to what each holds; never more than they hold), so the map and the record stay equal.
///  7. Drying, only for materials with an "evaporation_rate" (a per-material parameter this policy declares;
///     absorption/evaporation.hpp): solvent leaves the free surface into the air, the liquid at the contact line
///     is refilled from inside (carrying pigment outward), and a particle that has dried leaves its pigment on the
///     paper (or, off the paper, in the liquid around it). It needs a sheet: a drop drying on canvas stands on a
///     paper with r_c = 0.
///
/// Glazing: dry_paper(), called between washes, seals the pigment deposited so far as a dried layer of the map (fixed:
/// lifting and wicking transport act on the active layer only) and dries the sheet; a renderer composites the layers
/// with Kubelka-Munk, the new wash over the dried one.
///
/// particle_set::penetrations() of a standing particle is set to the front l_c of the cell under its centre
/// (a copy of the paper's state, for display); absorbed_volumes() is its running charge, m^3.
///
/// Everything moved is conserved: pigment in the fluid + on the paper, and liquid volume in the fluid +
/// wetness + residue + evaporated, equal their initial totals to round-off (tests/absorption).
///
/// Cost and parallelism: the contact search (steps 1, 5) runs over the fluid particles in parallel in
/// gather form. Steps 2-4 and the transfers run serially in a fixed order (standing particles sorted by
/// height and id, cells in index order), over the standing particles and the wet cells only: deterministic
/// for any thread count, no atomics.
///
/// Caveats: the map assumes horizontal sheets (normal +y) and covers all paper particles of the scene
/// (set up on the first sub-step). The paper state lives in this policy, so advance()'s roll-back on a
/// non-finite state (which restores particles and boundary) does not undo its last transfers.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <tuple>
#include <vector>

#include "paintsph/absorption/evaporation.hpp"
#include "paintsph/absorption/granulation.hpp"
#include "paintsph/absorption/paper_map.hpp"
#include "paintsph/absorption/paper_sheet.hpp"
#include "paintsph/absorption/washburn.hpp"
#include "paintsph/core/parallel.hpp"
#include "paintsph/core/step_interval.hpp"
#include "paintsph/policies.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace absorption {

/// Where the hydrostatic pressure P_h of Eq. 9 comes from.
enum class hydrostatic_model : std::uint8_t {
  none,               ///< P_h = 0: capillary pressure only
  particle_pressure,  ///< P_h = the largest SPH pressure of the liquid standing on the cell, clamped to [0, rho0 |g| max_column]
};

/// Counters of the policy since construction (or reset_statistics()).
struct absorption_statistics {
  std::size_t contacts = 0;       ///< liquid particles touching absorbing paper in the last sub-step (contact deposition)
  std::size_t absorbing = 0;      ///< liquid particles standing on absorbing paper in the last sub-step (step 1)
  std::size_t covered_cells = 0;  ///< map cells under standing liquid in the last sub-step
  std::size_t wet_cells = 0;      ///< map cells holding liquid (or reached by wicking), now
  int wicking_cycles = 0;         ///< explicit wicking sub-cycles of the last sub-step
  std::size_t absorbed = 0;       ///< particles absorbed (removed), total
  double absorbed_volume = 0;     ///< liquid volume moved into paper, m^3, total
  double residue_volume = 0;      ///< binder volume left on the surface, m^3, total
  double deposited_pigment = 0;   ///< pigment moved onto paper, kg, total over pigments
  std::size_t dried = 0;          ///< particles that dried (evaporated and removed), total
  double evaporated_volume = 0;   ///< liquid volume that went into the air, m^3, total
  double lifted_pigment = 0;      ///< pigment taken back from the paper into the fluid by lifting, kg, total over pigments

  /// Lists the members for save_state() (the struct has padding, which is not saved).
  template <class Archive>
  void state(Archive& a) {
    a(contacts, absorbing, covered_cells, wet_cells, wicking_cycles, absorbed, absorbed_volume, residue_volume, deposited_pigment,
      lifted_pigment, dried, evaporated_volume);
  }
};

/// The Lucas-Washburn absorption policy (see the file comment for the model).
class lucas_washburn {
 public:
  static constexpr bool enabled = true;  ///< always runs
  /// Settings.
  struct settings_type {
    real initial_penetration = real(1e-6);  ///< l0 of a dry cell's front, m, in [1e-9, 1e-3]
    real contact_distance =
        real(1.5);                ///< contact deposition when a paper particle is within this many spacings, in [0.1, 4] (and within h)
    real reach_height = real(2);  ///< liquid stands on the sheet when its centre is less than this many spacings above it, in [0.5, 8]
    real footprint = real(2);     ///< edge of a standing particle's footprint on the sheet, in particle sizes V^(1/3), in [1, 8]
    hydrostatic_model hydrostatic = hydrostatic_model::particle_pressure;  ///< source of P_h
    real max_column = real(0.05);                                          ///< cap of P_h as a liquid column height, m, in [0, 100]
    real deposition_rate = real(1);    ///< pigment settling rate in contact with absorbing paper, 1/s, in [0, 1e4]
    bool saturation = true;            ///< a cell's front stops at the sheet's thickness (its pores hold porosity * thickness)
    real wicking = real(1);            ///< scale of the sideways wicking diffusivity (1 = the Washburn-matched law, 0 = none), in [0, 100]
    real wet_threshold = real(1e-3);   ///< saturation a cell needs to wet a dry neighbour by wicking, in [0, 1]
    int max_wicking_cycles = 4096;     ///< cap of explicit wicking sub-cycles per sub-step (beyond it wicking lags), in [1, 1e6]
    real map_cell = 0;                 ///< paper map cell edge, m, 0 (= the particle spacing) or in [1e-7, 1]
    evaporation_settings evaporation;  ///< drying, for materials with an "evaporation_rate" (absorption/evaporation.hpp)
    /// Granulation: density of each pigment, kg/m^3, each in [0, 1e5]; empty = no granulation (the default). A pigment
    /// past the end, or no denser than the liquid depositing it, deposits by plain cloud-in-cell (granulation.hpp).
    std::vector<real> pigment_density;
    real granulation = 1;                  ///< granulation strength (g_k per unit relative excess density), in [0, 100]; 0 = off
    real granulation_height = real(5e-5);  ///< height scale h_s of the granulation weights, m, in [1e-7, 1e-2]
    int granulation_reach = 2;             ///< radius of the granulation tent, map cells, in [1, 4] (1 = the 2 x 2 cloud-in-cell cells)
    real lift_rate = 0;  ///< lifting: rate at which liquid in contact takes back deposited pigment, 1/s, in [0, 1e4]; 0 = off
    /// Backruns and blooms: share of the active layer's deposited pigment that the sideways wicking carries with the liquid
    /// (paper_sheet.hpp), in [0, 1]; 0 = off (the default: the deposit stays where it landed).
    real wick_transport = 0;
    /// The sheet dries: liquid that has soaked into the paper leaves its surface at this rate, m/s (volume per area and
    /// second), in [0, 0.01]; 0 = the paper stays wet (the default). A wash dries from wet to damp to dry.
    real paper_drying_rate = 0;
    /// The paper steps at most this often, s, in [0, 1]; 0 = every sub-step (the default). With an interval the policy
    /// waits until the sub-steps since its last step add up to it (to within 0.1%) and then takes them as one step of
    /// that length: the l^2 fronts, the settling 1 - exp(-rate dt) and the wicking sub-cycles are exact for any step,
    /// so what changes is that contact, standing and removal are sampled once per interval. A game or an app that
    /// runs several sub-steps per frame pays for the paper once per frame (docs/validation.md "Paper interval").
    real interval = 0;

    /// Throws config_error naming the field when out of range.
    void validate() const {
      validate::in_range("absorption.initial_penetration", initial_penetration, real(1e-9), real(1e-3));
      validate::in_range("absorption.contact_distance", contact_distance, real(0.1), real(4));
      validate::in_range("absorption.reach_height", reach_height, real(0.5), real(8));
      validate::in_range("absorption.footprint", footprint, real(1), real(8));
      validate::in_range("absorption.max_column", max_column, real(0), real(100));
      validate::in_range("absorption.deposition_rate", deposition_rate, real(0), real(1e4));
      validate::in_range("absorption.wicking", wicking, real(0), real(100));
      validate::in_range("absorption.wet_threshold", wet_threshold, real(0), real(1));
      validate::in_range("absorption.max_wicking_cycles", max_wicking_cycles, 1, 1000000);
      validate::in_range("absorption.map_cell", map_cell, real(0), real(1));
      for (std::size_t k = 0; k < pigment_density.size(); ++k)
        validate::in_range("absorption.pigment_density[" + std::to_string(k) + "]", pigment_density[k], real(0), real(1e5));
      validate::in_range("absorption.granulation", granulation, real(0), real(100));
      validate::in_range("absorption.granulation_height", granulation_height, real(1e-7), real(1e-2));
      validate::in_range("absorption.granulation_reach", granulation_reach, 1, 4);
      validate::in_range("absorption.lift_rate", lift_rate, real(0), real(1e4));
      validate::in_range("absorption.wick_transport", wick_transport, real(0), real(1));
      validate::in_range("absorption.paper_drying_rate", paper_drying_rate, real(0), real(0.01));
      validate::in_range("absorption.interval", interval, real(0), real(1));
      if (map_cell > 0 && map_cell < real(1e-7))  // the paper map's smallest cell (paper_map_spec::cell)
        validate::reject(
            config_error("absorption.map_cell", fmt::format("{}", map_cell), "0 (the particle spacing) or a value in [1e-07, 1] m"));
      evaporation.validate();
    }
  };
  settings_type settings;  ///< settings

  /// The per-material parameter this policy declares: "evaporation_rate", m/s, in [0, 0.01], default 0 (no drying).
  static std::vector<material_parameter_spec> material_parameters() { return {evaporation_rate_parameter}; }

  /// The paper pigment/residue/wetness map (invalid until the first sub-step with paper particles).
  [[nodiscard]] const paper_map& map() const noexcept { return sheet_.map(); }
  /// Writable map (e.g. to clear it between strokes; sheet().clear() also clears the fronts).
  [[nodiscard]] paper_map& map() noexcept { return sheet_.map(); }
  /// The paper state per map cell: fronts, credit, wicking (paper_sheet.hpp).
  [[nodiscard]] const paper_sheet& sheet() const noexcept { return sheet_; }
  /// Writable paper state.
  [[nodiscard]] paper_sheet& sheet() noexcept { return sheet_; }
  /// Lets the paper dry between washes (glazing): the pigment deposited so far is sealed as a dried layer under what is
  /// deposited next (paper_map::seal_layer), and the liquid in the sheet goes into the air (paper_sheet::dry, counted in
  /// statistics().evaporated_volume). Nothing happens before the first sub-step with paper. Throws config_error, and
  /// changes nothing, when the map already holds paper_map::max_dried_layers. Meant for paper with no liquid standing on
  /// it; liquid still standing keeps what it was charged and starts a new front on the dry paper.
  void dry_paper() {
    if (!sheet_.valid()) return;
    sheet_.map().seal_layer();
    stats_.evaporated_volume += sheet_.dry();
  }

  /// Counters.
  [[nodiscard]] const absorption_statistics& statistics() const noexcept { return stats_; }
  /// Zeroes the totals.
  void reset_statistics() noexcept { stats_ = {}; }

  /// Advances the paper's fronts, absorbs, wicks, deposits pigment and flags absorbed particles (file comment), every
  /// sub-step or, with settings.interval, once the sub-steps since the last paper step add up to the interval (the
  /// statistics then describe the last paper step).
  template <class Ctx>
  void apply(Ctx& ctx) {
    run_at_interval(clock_, settings.interval, ctx, [&] { step_paper(ctx); });
  }

  /// Absorption adds no limit: the l^2 update is exact for any dt and wicking sub-cycles internally.
  template <class Ctx>
  [[nodiscard]] real max_dt(const Ctx&) const noexcept {
    return no_dt_limit;
  }

  /// Lists what this policy carries from one sub-step to the next, for save_state() and restore_state()
  /// (core/state_archive.hpp).
  template <class Archive>
  void state(Archive& a) {
    a(sheet_, stats_, target_, state_, residue_, low_, demand_, offer_, clock_);
  }

 private:
  // One step of the paper over ctx.dt (the file comment's steps 1-7).
  template <class Ctx>
  void step_paper(Ctx& ctx) {
    auto& f = ctx.fluid;
    auto& b = ctx.boundary;
    const std::size_t n = f.size();
    stats_.contacts = 0;
    stats_.absorbing = 0;
    stats_.covered_cells = 0;
    stats_.wicking_cycles = 0;
    if (b.size() == 0 || ctx.papers.empty()) return;
    if (!sheet_.valid()) {
      const real cell = settings.map_cell > 0 ? settings.map_cell : ctx.spacing;
      if (!sheet_.init(b, ctx.papers, ctx.spacing, cell, f.pigment_count())) return;
      cover_.assign(sheet_.map().cell_count(), cell_sum{});
      low_.assign(cover_.size(), 0.0);
      demand_.assign(cover_.size(), 0.0);
      offer_.assign(cover_.size(), 0.0);
    }
    const paper_map& map = sheet_.map();
    // Scratch per cell; a sheet restored by restore_state() into a simulation that never stepped has none yet.
    if (cover_.size() != map.cell_count()) cover_.assign(map.cell_count(), cell_sum{});
    const double dt = static_cast<double>(ctx.dt);

    const auto x = f.positions();
    const auto m = f.masses();
    const auto p = f.pressures();
    const auto mat = f.materials();
    const auto ids = f.ids();
    const auto pen = f.penetrations();
    const auto absorbed = f.absorbed_volumes();
    const real h = ctx.kernel.support();
    const real reach = std::min(settings.contact_distance * ctx.spacing, h);
    const real reach2 = reach * reach;
    const real top = map.spec().surface_y + settings.reach_height * ctx.spacing, bottom = map.spec().surface_y - ctx.spacing;

    // 1 + 5 (contact search): gather form, each particle writes its own slots.
    target_.assign(n, none);
    state_.assign(n, 0);
    parallel_for_each(n, [&](std::size_t i) {
      const fluid_material& liquid = ctx.materials[mat[i]];
      // A particle already charged keeps standing a little higher (it is jostled while its place refills).
      const real ceiling = absorbed[i] > 0 ? top + 2 * ctx.spacing : top;
      if (liquid.absorbable_fraction > 0 && x[i].y() < ceiling && x[i].y() > bottom && sheet_.absorbs(map.cell_of(x[i].x(), x[i].z()))) {
        const real u = (x[i].x() - map.origin().x()) / map.cell_size(), v = (x[i].z() - map.origin().y()) / map.cell_size();
        if (u >= 0 && v >= 0 && u < static_cast<real>(map.columns()) && v < static_cast<real>(map.rows())) state_[i] = 1;
      }
      std::uint32_t best = none;
      real best_d2 = reach2;
      for (const std::uint32_t k : ctx.boundary_neighbors.of(i)) {
        if (b.kinds[k] != boundary_kind::paper) continue;
        const real d2 = ctx.separation(x[i], b.positions[k]).squaredNorm();
        if (d2 <= best_d2 && b.papers[k] < ctx.papers.size()) {
          best_d2 = d2;
          best = k;
        }
      }
      if (best == none) return;
      const paper_material& paper = ctx.papers[b.papers[best]];
      if (paper.capillary_radius > 0 && paper.absorbency_at(x[i].x(), x[i].z()) > 0) target_[i] = best;
    });

    // 2. Fronts of the cells under standing liquid.
    order_.clear();
    for (std::size_t i = 0; i < n; ++i)
      if (state_[i] == 1) order_.emplace_back(x[i].y(), ids[i], i);
    std::sort(order_.begin(), order_.end());
    stats_.absorbing = order_.size();
    const double g = static_cast<double>(ctx.gravity.norm()), column = static_cast<double>(settings.max_column);
    const bool use_pressure = settings.hydrostatic == hydrostatic_model::particle_pressure;
    const double area = static_cast<double>(map.cell_area());
    touched_.clear();
    // The footprint cells of each standing particle, in order_ order: computed once here, read again in step 3.
    foot_.clear();
    foot_offsets_.assign(1, 0);
    for (const auto& [y, id, i] : order_) {
      const fluid_material& liquid = ctx.materials[mat[i]];
      const double rho0 = static_cast<double>(liquid.rest_density);
      const double volume = static_cast<double>(m[i]) / rho0;
      const double side = std::cbrt(volume);
      const double need = std::max(0.0, static_cast<double>(liquid.absorbable_fraction) * volume - static_cast<double>(absorbed[i]));
      const double mu = static_cast<double>(liquid.dynamic_viscosity), gamma = static_cast<double>(liquid.surface_tension);
      const double ph = use_pressure ? std::clamp(static_cast<double>(p[i]), 0.0, rho0 * g * column) : 0.0;
      // A standing particle wets its whole footprint (the liquid of a thin layer is a film between the
      // particles, not islands of their own size): footprint^2 V^(2/3).
      const double wetted = side * side * static_cast<double>(settings.footprint) * static_cast<double>(settings.footprint);
      sheet_.footprint(x[i].x(), x[i].z(), static_cast<real>(side) * settings.footprint, cells_);
      foot_.insert(foot_.end(), cells_.begin(), cells_.end());
      foot_offsets_.push_back(foot_.size());
      for (const cell_weight& w : cells_) {
        cell_sum& s = cover_[w.cell];
        if (!(s.coverage > 0)) touched_.push_back(w.cell);
        s.coverage += w.weight * wetted / area;
        s.supply += w.weight * need;
        s.weight += w.weight;
        s.gamma_over_mu += w.weight * gamma / mu;
        s.inverse_mu += w.weight / mu;
        s.pressure = std::max(s.pressure, ph);
      }
    }
    std::sort(touched_.begin(), touched_.end());
    const double l0 = static_cast<double>(settings.initial_penetration);
    for (const std::size_t c : touched_) {
      cell_sum& s = cover_[c];
      washburn_params w;
      w.viscosity = s.weight / s.inverse_mu;
      w.surface_tension = s.gamma_over_mu / s.inverse_mu;
      w.extra_pressure = s.pressure;
      sheet_.intake(c, w, s.coverage, s.supply, dt, l0, settings.saturation);
      s = cell_sum{};
    }
    stats_.covered_cells = touched_.size();

    // 3. Absorption: lowest first. Over each cell the particles within half a spacing of the lowest one
    //    standing there (its bottom layer) share the cell's pending volume in proportion to what they still
    //    hold (footprint weight times f V - charge), so a layer drains evenly and leaves together; the
    //    layers above are charged only once the bottom one has gone.
    const double band = 0.5 * static_cast<double>(ctx.spacing);
    for (const std::size_t c : touched_) {
      low_[c] = std::numeric_limits<double>::infinity();
      demand_[c] = 0;
      offer_[c] = sheet_.pending(c);
    }
    const auto footprint_of = [&](std::size_t q) {
      return std::span<const cell_weight>(foot_.data() + foot_offsets_[q], foot_offsets_[q + 1] - foot_offsets_[q]);
    };
    for (std::size_t q = 0; q < order_.size(); ++q) {
      const auto& [y, id, i] = order_[q];
      const fluid_material& liquid = ctx.materials[mat[i]];
      const double volume = static_cast<double>(m[i]) / static_cast<double>(liquid.rest_density);
      const double need = std::max(0.0, static_cast<double>(liquid.absorbable_fraction) * volume - static_cast<double>(absorbed[i]));
      for (const cell_weight& w : footprint_of(q)) {
        if (low_[w.cell] == std::numeric_limits<double>::infinity()) low_[w.cell] = static_cast<double>(y);
        if (static_cast<double>(y) < low_[w.cell] + band) demand_[w.cell] += w.weight * need;
      }
    }
    residue_.assign(n, 0.0);
    for (std::size_t q = 0; q < order_.size(); ++q) {
      const auto& [y, id, i] = order_[q];
      const fluid_material& liquid = ctx.materials[mat[i]];
      const double volume = static_cast<double>(m[i]) / static_cast<double>(liquid.rest_density);
      const double soak = static_cast<double>(liquid.absorbable_fraction) * volume;
      double charged = std::min(static_cast<double>(absorbed[i]), soak);
      const double need = soak - charged;
      for (const cell_weight& w : footprint_of(q)) {
        const std::size_t c = w.cell;
        if (!(static_cast<double>(y) < low_[c] + band) || !(demand_[c] > 0)) continue;
        const double share = w.weight * need;
        charged += sheet_.take(c, std::min({share, offer_[c] * share / demand_[c], soak - charged}));
      }
      pen[i] = static_cast<real>(sheet_.penetration(map.cell_of(x[i].x(), x[i].z())));
      // Leaves when charged to within a few ulps of the library scalar (the charge is stored in it).
      if (charged < soak * (1 - 8 * static_cast<double>(std::numeric_limits<real>::epsilon()))) {
        absorbed[i] = static_cast<real>(charged);
        continue;
      }
      absorbed[i] = static_cast<real>(soak);
      const auto foot = footprint_of(q);
      cells_.assign(foot.begin(), foot.end());
      for (cell_weight& w : cells_) w.weight *= soak;  // its liquid goes into the sheet under it
      sheet_.deposit_volumes(cells_, static_cast<double>(liquid.surface_tension) / static_cast<double>(liquid.dynamic_viscosity));
      residue_[i] = volume - soak;
      ctx.remove[i] = 1;
      state_[i] = gone;
      ++stats_.absorbed;
      stats_.absorbed_volume += soak;
    }

    // 4. Sideways wicking inside the sheet.
    stats_.wicking_cycles = sheet_.wick(dt, static_cast<double>(settings.wicking), static_cast<double>(settings.wet_threshold),
                                        settings.max_wicking_cycles, static_cast<double>(settings.wick_transport));
    if (settings.paper_drying_rate > 0) stats_.evaporated_volume += sheet_.evaporate(static_cast<double>(settings.paper_drying_rate) * dt);
    stats_.wet_cells = sheet_.wet_cells();
    sheet_.sync_boundary(b);

    // 7. Drying: solvent into the air; dried particles leave their pigment below (with the deposit, 5).
    if (evaporation_.prepare(ctx.materials))
      stats_.evaporated_volume += evaporation_.apply(ctx, settings.evaporation, state_, residue_, stats_.dried);
    if (settings.lift_rate > 0) lift_pigment(ctx);  // 6. before the deposit (file comment)

    // Pigment and residue onto the paper: serial in particle order (deterministic, no atomics).
    const std::size_t kp = f.pigment_count(), kb = std::min(kp, b.pigment_count);
    const double settle = 1.0 - std::exp(-static_cast<double>(settings.deposition_rate) * dt);
    paper_map& out = sheet_.map();
    for (std::size_t i = 0; i < n; ++i) {
      const bool left = state_[i] == gone;
      if (target_[i] == none && !left) continue;
      if (target_[i] != none) ++stats_.contacts;
      const double rate = target_[i] != none ? settle : 0.0;
      if (!left && !(rate > 0)) continue;
      weigh_paper(ctx, i);
      const auto c = f.concentration(i);
      const double mi = static_cast<double>(m[i]);
      for (std::size_t k = 0; k < kp; ++k) {
        const real before = c[k];
        const real after = left ? real(0) : static_cast<real>(static_cast<double>(before) * (1.0 - rate));
        const double mass = mi * (static_cast<double>(before) - static_cast<double>(after));
        if (!(mass > 0)) continue;
        c[k] = after;
        deposit_pigment(ctx, i, k, mass);
        for (std::size_t q = 0; k < kb && q < weights_.size(); ++q) {  // (a boundary built with fewer pigments: map only)
          b.deposited[static_cast<std::size_t>(paper_ids_[q]) * b.pigment_count + k] += mass * weights_[q];
        }
        stats_.deposited_pigment += mass;
      }
      if (!left) continue;
      if (residue_[i] > 0) out.deposit_residue(x[i].x(), x[i].z(), residue_[i]);
      stats_.residue_volume += std::max(residue_[i], 0.0);
    }
  }

  static constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  static constexpr std::uint8_t gone = evaporation_pass::gone;  // state_ of a particle absorbed or dried in this sub-step

  // What stands over one cell in this sub-step (sums over footprints).
  struct cell_sum {
    double coverage = 0;       // covered fraction of the cell
    double supply = 0;         // absorbable volume still to be charged over it, m^3
    double weight = 0;         // sum of footprint weights over it
    double gamma_over_mu = 0;  // weighted gamma/mu, m/s
    double inverse_mu = 0;     // weighted 1/mu, 1/(Pa s)
    double pressure = 0;       // largest clamped P_h, Pa
  };

  // Kernel weights (normalised to sum 1) of the paper particles around fluid particle i; without any, the
  // paper particles of the cell under it (or its contact particle).
  template <class Ctx>
  void weigh_paper(const Ctx& ctx, std::size_t i) {
    const auto& b = ctx.boundary;
    const vec3 xi = ctx.fluid.positions()[i];
    paper_ids_.clear();
    weights_.clear();
    double sum = 0;
    for (const std::uint32_t k : ctx.boundary_neighbors.of(i)) {
      if (b.kinds[k] != boundary_kind::paper) continue;
      const double w = static_cast<double>(ctx.kernel.value(ctx.separation(xi, b.positions[k]).norm()));
      if (!(w > 0)) continue;
      paper_ids_.push_back(k);
      weights_.push_back(w);
      sum += w;
    }
    if (sum > 0) {
      for (double& w : weights_) w /= sum;
      return;
    }
    if (target_[i] != none) {
      paper_ids_.assign(1, target_[i]);
      weights_.assign(1, 1.0);
      return;
    }
    const auto under = sheet_.papers_of(sheet_.map().cell_of(xi.x(), xi.z()));
    paper_ids_.assign(under.begin(), under.end());
    weights_.assign(under.size(), 1.0 / static_cast<double>(std::max<std::size_t>(under.size(), 1)));
  }

  // Deposits `mass` kg of pigment k of fluid particle i onto the map: granulated (granulation.hpp) when on, else
  // cloud-in-cell.
  template <class Ctx>
  void deposit_pigment(const Ctx& ctx, std::size_t i, std::size_t k, double mass) {
    const vec3 xi = ctx.fluid.positions()[i];
    const double g = k < settings.pigment_density.size()
                         ? granulation_exponent(static_cast<double>(settings.granulation), static_cast<double>(settings.pigment_density[k]),
                                                static_cast<double>(ctx.materials[ctx.fluid.materials()[i]].rest_density))
                         : 0.0;
    if (!(g > 0)) {
      sheet_.map().deposit_pigment(xi.x(), xi.z(), k, mass);
      return;
    }
    granulation_.prepare(sheet_, ctx.papers);
    granulation_.deposit(sheet_.map(), xi.x(), xi.z(), k, mass, g, static_cast<double>(settings.granulation_height),
                         settings.granulation_reach);
  }

  // 6. Lifting: each particle in contact, serially in index order, takes back the fraction 1 - exp(-lift_rate dt) of the
  // pigment on the map under its footprint (edge V^(1/3)), and the same mass from the deposited record of its paper
  // neighbours in proportion to what each holds (at most all of it). Conserves map + fluid and record + fluid.
  template <class Ctx>
  void lift_pigment(Ctx& ctx) {
    auto& f = ctx.fluid;
    auto& b = ctx.boundary;
    paper_map& map = sheet_.map();
    const std::size_t kp = std::min(f.pigment_count(), map.pigment_count()), kb = std::min(kp, b.pigment_count);
    if (kp == 0) return;
    const double take = 1.0 - std::exp(-static_cast<double>(settings.lift_rate) * static_cast<double>(ctx.dt));
    const double cell_area = static_cast<double>(map.cell_size()) * static_cast<double>(map.cell_size());
    const auto x = f.positions();
    const auto m = f.masses();
    const auto mat = f.materials();
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (target_[i] == none || state_[i] == gone) continue;
      const double side = std::cbrt(static_cast<double>(m[i]) / static_cast<double>(ctx.materials[mat[i]].rest_density));
      sheet_.footprint(x[i].x(), x[i].z(), static_cast<real>(side), cells_);
      if (cells_.empty()) continue;
      weigh_paper(ctx, i);
      const double foot = side * side;
      const auto c = f.concentration(i);
      for (std::size_t k = 0; k < kp; ++k) {
        double want = 0;  // kg under the footprint times the fraction taken
        for (const cell_weight& w : cells_) want += map.cell_pigment(w.cell, k) * std::min(w.weight * foot, cell_area);
        want *= take;
        if (!(want > 0)) continue;
        double held = 0;  // what the record of the paper neighbours holds
        if (k < kb)
          for (std::size_t q = 0; q < paper_ids_.size(); ++q)
            if (weights_[q] > 0) held += b.deposited[static_cast<std::size_t>(paper_ids_[q]) * b.pigment_count + k];
        // What the concentration can carry in the library scalar (rounded down): the mass moved, exactly.
        const double mi = static_cast<double>(m[i]), can = k < kb ? std::min(want, held) : want;
        const real before = c[k];
        real after = static_cast<real>(static_cast<double>(before) + can / mi);
        if (mi * (static_cast<double>(after) - static_cast<double>(before)) > can) after = std::nextafter(after, before);
        const double lifted = mi * (static_cast<double>(after) - static_cast<double>(before));
        if (!(lifted > 0)) continue;
        const double scale = take * lifted / want;
        for (const cell_weight& w : cells_)
          map.add_cell_pigment(w.cell, k, -map.cell_pigment(w.cell, k) * scale * std::min(w.weight * foot / cell_area, 1.0));
        if (k < kb)
          for (std::size_t q = 0; q < paper_ids_.size(); ++q) {
            if (!(weights_[q] > 0)) continue;
            double& d = b.deposited[static_cast<std::size_t>(paper_ids_[q]) * b.pigment_count + k];
            d -= d * (lifted / held);
          }
        c[k] = after;
        stats_.lifted_pigment += lifted;
      }
    }
  }

  paper_sheet sheet_;
  evaporation_pass evaporation_;
  granulation granulation_;
  absorption_statistics stats_;
  step_interval clock_;  // sub-steps since the last paper step (settings.interval)
  std::vector<std::uint32_t> target_, paper_ids_;
  std::vector<std::uint8_t> state_;  // 1 = standing on absorbing paper, gone (2) = absorbed or dried in this sub-step
  std::vector<double> weights_, residue_;
  std::vector<cell_sum> cover_;
  std::vector<double> low_, demand_, offer_;  // per cell: lowest standing particle (m), bottom layer's need and pending (m^3)
  std::vector<cell_weight> cells_, foot_;     // scratch; the footprints of the standing particles (foot_offsets_)
  std::vector<std::size_t> foot_offsets_;     // order_ entry q covers foot_[foot_offsets_[q], foot_offsets_[q + 1])
  std::vector<std::size_t> touched_;
  std::vector<std::tuple<real, particle_id, std::size_t>> order_;
};

static_assert(step_policy<lucas_washburn>);

}  // namespace absorption

PAINTSPH_NAMESPACE_END
