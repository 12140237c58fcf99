#pragma once
/// @file
/// Shared helpers of the painting scenes (Pollock, flower, logo into solvent): top-down maps of what is
/// on a horizontal sheet (normal +y), a Kubelka–Munk render of them, and conservation accounting.
///
/// The maps are laid out like absorption::paper_map: cells of edge `cell` over the sheet's (x, z) plane,
/// cell (iu, iv) centred at (x0 + (iu + 1/2) cell, z0 + (iv + 1/2) cell), iu fastest. They are returned as
/// splat::map2 whose node (iu, iv) is that cell centre, so a K-component pigment map is directly a
/// Kubelka–Munk layer (image pixel (iu, iv); row 0 = smallest z, i.e. the view from above with x to the
/// right and +z down the image).
///
///   pigment   kg/m^2 per component: what the absorption policy deposited on the paper (its paper_map, if
///             the simulation has one) + what the liquid standing on the sheet carries (fluid particles'
///             m_j c_jk, splatted with the 2D kernel of support h; raw sums, so amounts per area).
///   height    m: binder residue left by absorption + standing liquid volume per area (m_j / rho0_j).
///
/// Works for any basic_simulation: policies whose absorption slot has no paper map (absorption::none)
/// simply contribute nothing from the paper.
///
/// Conservation: painting_totals sums (in double, in particle order, so deterministically) the pigment
/// per component and the liquid volume and mass in the fluid particles plus what the paper took (map
/// pigment, wetness and residue volumes). A scene records the totals of its initial particles and adds
/// every emitted batch (add_particles_to), then compares with conservation_error().

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "paintsph/absorption/paper_map.hpp"
#include "paintsph/core/boundary_set.hpp"
#include "paintsph/core/image.hpp"
#include "paintsph/core/particle_set.hpp"
#include "paintsph/core/validate.hpp"
#include "paintsph/render/kubelka_munk.hpp"
#include "paintsph/splat/grid.hpp"
#include "paintsph/splat/splatter.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace scenes {

namespace detail {
/// True when the absorption policy of Sim keeps an absorption::paper_map (lucas_washburn does).
template <class Sim>
concept has_paper_map = requires(const Sim& s) {
  { s.absorption_policy().map() } -> std::convertible_to<const absorption::paper_map&>;
};
/// True when the absorption policy has a map_cell setting.
template <class Sim>
concept has_map_cell = requires(const Sim& s) {
  s.absorption_policy().settings.map_cell;
};
}  // namespace detail

/// Where the top-down maps lie and what they count.
struct painting_view {
  absorption::paper_map_spec grid;                          ///< cells over the sheet and its top surface height
  real support = 0;                                         ///< splat kernel support for the liquid, m (finite, > 0)
  real max_height = std::numeric_limits<real>::infinity();  ///< liquid higher than this above grid.surface_y is left
                                                            ///< out (e.g. paint still in flight), m (> 0; inf = all)

  /// Throws config_error naming the field for any value out of range.
  void validate() const {
    grid.validate();
    validate::positive("painting_view.support", support);
    if (!std::isgreater(max_height, real(0)))
      PAINTSPH_THROW config_error("painting_view.max_height", fmt::format("{}", max_height), "a value > 0 m (inf = all)");
  }
  /// The map2 plane of the cell centres (u = +x, v = +z, spacing = cell).
  [[nodiscard]] splat::plane_spec plane() const {
    splat::plane_spec p;
    p.origin = vec3(grid.origin.x() + real(0.5) * grid.cell, grid.surface_y, grid.origin.y() + real(0.5) * grid.cell);
    p.u_axis = vec3::UnitX();
    p.v_axis = vec3::UnitZ();
    p.spacing = grid.cell;
    p.dims = {grid.columns, grid.rows};
    return p;
  }
};

/// The view over every paper particle of `sim` (or every boundary particle when there is no paper), laid
/// out exactly as lucas_washburn lays out its map: cell = `cell` if > 0, else the policy's map_cell if set,
/// else the particle spacing; surface half a spacing above the highest paper particle. Support = the
/// simulation's kernel support h. Throws config_error when the simulation has no boundary particles.
template <class Sim>
[[nodiscard]] painting_view view_of_paper(const Sim& sim, real cell = 0) {
  const boundary_set& b = sim.boundary();
  bool any_paper = false;
  for (std::size_t k = 0; k < b.size() && !any_paper; ++k) any_paper = b.kinds[k] == boundary_kind::paper;
  vec3 lo = vec3::Constant(std::numeric_limits<real>::max()), hi = vec3::Constant(std::numeric_limits<real>::lowest());
  bool any = false;
  for (std::size_t k = 0; k < b.size(); ++k) {
    if (any_paper && b.kinds[k] != boundary_kind::paper) continue;
    lo = lo.cwiseMin(b.positions[k]);
    hi = hi.cwiseMax(b.positions[k]);
    any = true;
  }
  if (!any) PAINTSPH_THROW config_error("view_of_paper.boundary", "no boundary particles", "a scene with paper or wall particles");
  const real s = sim.settings().spacing;
  real c = cell;
  if constexpr (detail::has_map_cell<Sim>) {
    if (!(c > 0)) c = sim.absorption_policy().settings.map_cell;
  }
  if (!(c > 0)) c = s;
  const real half = real(0.5) * s;
  painting_view v;
  v.grid = absorption::paper_map_spec::covering(lo - vec3::Constant(half), hi + vec3::Constant(half), c, hi.y() + half);
  v.support = sim.settings().support();
  return v;
}

namespace detail {
// Adds a paper_map layer (values per cell, `stride` per cell, component k) into a map2 of the view's
// layout: cell by cell when the layouts match, else each source cell's content goes to the target cell
// holding its centre (conservative, blocky).
inline void add_paper_layer(const absorption::paper_map& src, std::span<const real> layer, std::size_t stride, std::size_t k,
                            const painting_view& view, splat::map2& out, std::size_t out_k) {
  const auto& a = src.spec();
  const auto& b = view.grid;
  const bool same = a.columns == b.columns && a.rows == b.rows && a.cell == b.cell && a.origin == b.origin;
  const std::size_t oc = out.components();
  const double area_ratio =
      static_cast<double>(a.cell) * static_cast<double>(a.cell) / (static_cast<double>(b.cell) * static_cast<double>(b.cell));
  for (int iv = 0; iv < a.rows; ++iv)
    for (int iu = 0; iu < a.columns; ++iu) {
      const real value = layer[src.index(iu, iv) * stride + k];
      if (value == real(0)) continue;
      if (same) {
        out.values()[out.index(iu, iv) * oc + out_k] += value;
        continue;
      }
      const real x = a.origin.x() + (static_cast<real>(iu) + real(0.5)) * a.cell;
      const real z = a.origin.y() + (static_cast<real>(iv) + real(0.5)) * a.cell;
      const int tu = static_cast<int>(std::floor((x - b.origin.x()) / b.cell));
      const int tv = static_cast<int>(std::floor((z - b.origin.y()) / b.cell));
      if (tu < 0 || tv < 0 || tu >= b.columns || tv >= b.rows) continue;
      real& d = out.values()[out.index(tu, tv) * oc + out_k];
      d = static_cast<real>(static_cast<double>(d) + static_cast<double>(value) * area_ratio);
    }
}

// Splats `per_particle` (components values per particle, amounts in kg or m^3) onto the view's plane as
// amounts per area (uniform volume 1, raw sums) and adds them into out.
inline void add_liquid(const particle_set& fluid, const std::vector<real>& per_particle, std::size_t components, const painting_view& view,
                       splat::map2& out) {
  if (fluid.empty() || components == 0) return;
  splat::particle_source src;
  src.positions = fluid.positions();
  src.uniform_volume = 1;
  std::vector<std::uint8_t> skip;
  if (std::isfinite(view.max_height)) {
    skip.assign(fluid.size(), std::uint8_t{0});
    for (std::size_t i = 0; i < fluid.size(); ++i) skip[i] = fluid.positions()[i].y() - view.grid.surface_y > view.max_height ? 1 : 0;
    src.skip = skip;
  }
  splat::splat_settings st;
  st.support = view.support;
  st.mode = splat::normalization::raw;
  const splat::map2 m = splat::splat_to_plane(src, splat::field_view::multi(per_particle, components), view.plane(), st);
  const auto mv = m.values();
  const auto ov = out.values();
  for (std::size_t q = 0; q < mv.size(); ++q) ov[q] += mv[q];
}
}  // namespace detail

/// Pigment per area on the sheet, kg/m^2, one component per pigment (see the file comment): the paper's
/// deposits plus the standing liquid's load. Throws config_error on a bad view.
template <class Sim>
[[nodiscard]] splat::map2 pigment_map(const Sim& sim, const painting_view& view) {
  view.validate();
  const particle_set& f = sim.particles();
  const std::size_t k = f.pigment_count();
  splat::map2 out(view.plane(), std::max<std::size_t>(k, 1));
  if (k == 0) return out;
  if constexpr (detail::has_paper_map<Sim>) {
    const absorption::paper_map& pm = sim.absorption_policy().map();
    if (pm.valid())
      for (std::size_t q = 0; q < std::min(k, pm.pigment_count()); ++q)
        detail::add_paper_layer(pm, pm.pigment(), pm.pigment_count(), q, view, out, q);
  }
  std::vector<real> load(f.size() * k);
  const auto m = f.masses();
  for (std::size_t i = 0; i < f.size(); ++i)
    for (std::size_t q = 0; q < k; ++q) load[i * k + q] = m[i] * f.concentration(i)[q];
  detail::add_liquid(f, load, k, view, out);
  return out;
}

/// Pigment per area of the paper map's dried layer `layer` (0 = just under the active one; paper_map::seal_layer), kg/m^2,
/// on the view's grid (zero where the map has no such layer). Throws config_error on a bad view.
template <class Sim>
[[nodiscard]] splat::map2 dried_pigment_map(const Sim& sim, const painting_view& view, std::size_t layer) {
  view.validate();
  const std::size_t k = sim.particles().pigment_count();
  splat::map2 out(view.plane(), std::max<std::size_t>(k, 1));
  if constexpr (detail::has_paper_map<Sim>) {
    const absorption::paper_map& pm = sim.absorption_policy().map();
    if (pm.valid() && layer < pm.dried_layers())
      for (std::size_t q = 0; q < std::min(k, pm.pigment_count()); ++q)
        detail::add_paper_layer(pm, pm.dried_layer(layer), pm.pigment_count(), q, view, out, q);
  }
  return out;
}

/// Standing height on the sheet, m: binder residue left by absorption + standing liquid volume per area
/// (m_j / rho0 of the particle's material). Throws config_error on a bad view.
template <class Sim>
[[nodiscard]] splat::map2 height_map(const Sim& sim, const painting_view& view) {
  view.validate();
  splat::map2 out(view.plane(), 1);
  if constexpr (detail::has_paper_map<Sim>) {
    const absorption::paper_map& pm = sim.absorption_policy().map();
    if (pm.valid()) detail::add_paper_layer(pm, pm.residue(), 1, 0, view, out, 0);
  }
  const particle_set& f = sim.particles();
  std::vector<real> volume(f.size());
  const auto m = f.masses();
  const auto mat = f.materials();
  for (std::size_t i = 0; i < f.size(); ++i) volume[i] = m[i] / sim.materials()[mat[i]].rest_density;
  detail::add_liquid(f, volume, 1, view, out);
  return out;
}

/// Kubelka–Munk render of a pigment map (kg/m^2 per component) over the paper colour of `km`: one pixel
/// per cell. km.pigments must hold one pigment per map component; km.thickness_scale (m^2/kg) converts
/// amounts to KM layer thicknesses. Throws config_error on mismatched sizes or bad settings.
[[nodiscard]] inline image render_painting(const splat::map2& pigment, const render::km_settings& km) {
  render::km_input in;
  in.width = static_cast<std::size_t>(pigment.width());
  in.height = static_cast<std::size_t>(pigment.height());
  in.layers.push_back(pigment.values());
  return render::kubelka_munk(in, km);
}

/// What a painting holds, summed in double over fluid particles and what the paper absorbed.
struct painting_totals {
  std::vector<double> pigment;  ///< kg per pigment component: fluid m_j c_jk + paper map deposits
  double liquid_volume = 0;     ///< m^3: fluid m_j / rho0_j + absorbed (wetness) + residue volume + evaporated volume
  double liquid_mass = 0;       ///< kg: fluid particle masses only (the paper map keeps volumes, not masses; with
                                ///< absorption::none this is all the liquid)
};

/// Adds the contents of fluid particles [first, last) of `sim` to `t` (e.g. a freshly emitted batch, or
/// the initial particles). Resizes t.pigment to the pigment count if needed.
template <class Sim>
void add_particles_to(const Sim& sim, std::size_t first, std::size_t last, painting_totals& t) {
  const particle_set& f = sim.particles();
  const std::size_t k = f.pigment_count();
  if (t.pigment.size() < k) t.pigment.resize(k, 0.0);
  const auto m = f.masses();
  const auto mat = f.materials();
  last = std::min(last, f.size());
  for (std::size_t i = first; i < last; ++i) {
    const double mi = static_cast<double>(m[i]);
    for (std::size_t q = 0; q < k; ++q) t.pigment[q] += mi * static_cast<double>(f.concentration(i)[q]);
    t.liquid_volume += mi / static_cast<double>(sim.materials()[mat[i]].rest_density);
    t.liquid_mass += mi;
  }
}

/// The totals of `sim` now: every fluid particle plus the paper map's pigment, wetness and residue.
template <class Sim>
[[nodiscard]] painting_totals measure_totals(const Sim& sim) {
  painting_totals t;
  t.pigment.assign(sim.particles().pigment_count(), 0.0);
  add_particles_to(sim, 0, sim.particles().size(), t);
  if constexpr (detail::has_paper_map<Sim>) {
    const absorption::paper_map& pm = sim.absorption_policy().map();
    if (pm.valid()) {
      for (std::size_t q = 0; q < std::min(t.pigment.size(), pm.pigment_count()); ++q) t.pigment[q] += pm.total_pigment(q);
      t.liquid_volume += pm.total_wetness_volume() + pm.total_residue_volume();
    }
  }
  if constexpr (requires { sim.absorption_policy().statistics().evaporated_volume; })
    t.liquid_volume += sim.absorption_policy().statistics().evaporated_volume;
  return t;
}

/// Relative conservation errors of `now` against `expected` (initial + emitted).
struct conservation_error {
  double pigment = 0;        ///< max over components of |now - expected| / expected (components with expected > 0)
  double liquid_volume = 0;  ///< |now - expected| / expected of the liquid volume

  /// Keeps the larger of each error and e's (the worst over the frames of a run).
  void keep_worst(const conservation_error& e) noexcept {
    pigment = std::max(pigment, e.pigment);
    liquid_volume = std::max(liquid_volume, e.liquid_volume);
  }
};

/// Compares two totals (see conservation_error).
[[nodiscard]] inline conservation_error compare_totals(const painting_totals& now, const painting_totals& expected) {
  conservation_error e;
  for (std::size_t q = 0; q < expected.pigment.size(); ++q) {
    if (!(expected.pigment[q] > 0)) continue;
    const double got = q < now.pigment.size() ? now.pigment[q] : 0.0;
    e.pigment = std::max(e.pigment, std::abs(got - expected.pigment[q]) / expected.pigment[q]);
  }
  if (expected.liquid_volume > 0) e.liquid_volume = std::abs(now.liquid_volume - expected.liquid_volume) / expected.liquid_volume;
  return e;
}

}  // namespace scenes

PAINTSPH_NAMESPACE_END
