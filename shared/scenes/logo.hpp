#pragma once
/// @file
/// The paper's Figure 8 (Lee et al. 2013, §6): the letters of a logo fall one after another into a pool of
/// solvent over absorbent paper; the pigment of each letter diffuses into the solvent and the paper takes up
/// what reaches it. Shared by examples/logo_into_solvent and tests/scenes/logo_test.cpp.
///
/// The scene: a tank of inner size pool_width x wall_height x pool_depth (x, y up, z) whose floor is a sheet of
/// paper (paper_layers particles thick) and whose four sides are plain walls, filled with solvent to
/// solvent_height. The logo is an image mask (dark pixels = paint), cut into letters at the empty image
/// columns between them; each letter is a slab letter_thickness thick (along z, centred in the tank), upright
/// in the x-y plane, its lowest particle drop_gap above the solvent. Letter k is released at
/// t = k release_interval with velocity (0, -drop_speed, 0) and carries pigment k mod K
/// (K = min(letters, max_pigments)) at concentration `concentration`; letter 0 is part of the built scene
/// (the builder needs one particle of every material), the others are added by release() with
/// basic_simulation::add_particles.
///
/// Parameter mapping: table1::material() (core/table1.hpp, the one mapping of every scene; docs/architecture.md,
/// "Table 1 mapping") of table1::logo_paint (mu_v = 40 Pa s -> nu 0.04 m^2/s, viscous only; omega_D = 0.002 ->
/// 2e-9 m^3/s; a binder: 0.9 of it soaks in, the gum stays as residue) and table1::logo_solvent (the paper gives
/// no viscosity: water's 1e-3 Pa s for absorption, flow viscosity raised to the resolution floor
/// table1::viscosity_floor(spacing), 9.7e-5 m^2/s at 1.2 mm; omega_D = 0.01 -> 1e-8 m^3/s). Table 1's flower
/// solvent (5e-3 m^2/s) made the pool so viscous that the letters stopped flat on its surface (measured: their
/// bottoms never went more than about 2 mm below it).
/// - r_c = 2.5e-4 (solvent), read as metres (the valid range is [0, 1e-3] m): capillaries of 0.25 mm, wide for
///   real paper (1-10 um). The sheet is 5 mm thick at porosity 0.5 (2.5 mm of liquid): the paper's front is per
///   place and a particle leaves the fluid once the place has drawn its whole volume, so a place must hold at
///   least one particle (porosity * thickness >= spacing); a real 0.2 mm sheet holds 0.1 mm and would keep every
///   particle standing once its front reached the back.
/// - gamma: the Table 1 values, 0.07275 N/m (solvent) and 0.028 N/m (binder).
/// - Densities: the paper gives none; both 1000 kg/m^3. A heavier paint (1300 kg/m^3, tried with the Table 1
///   solvent) did not sink either and halved the pigment that reached the solvent within 1.2 s (9.6% against
///   20%): the SPH density sum across a density jump pushes the two liquids apart.
/// - Particle counts: the paper's run has 9,006 paint, 37,180 solvent and 23,028 paper particles; at
///   spacing 0.7 mm (examples/logo_into_solvent --full) these dimensions give 9,074 paint, 36,400 solvent and
///   23,920 boundary particles (6,240 paper + 17,680 wall; we count all of them against the paper's "paper").
///   The defaults (1.2 mm) have about a fifth of the fluid particles.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "paintsph/absorption/lucas_washburn.hpp"
#include "paintsph/builder.hpp"
#include "paintsph/core/image.hpp"
#include "paintsph/core/table1.hpp"
#include "paintsph/diffusion/curvature_fick.hpp"
#include "paintsph/forces/implicit_viscosity.hpp"
#include "paintsph/io/png.hpp"
#include "paintsph/render/kubelka_munk.hpp"
#include "paintsph/splat/splatter.hpp"
#include "scenes/painting.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace scenes {

/// The policies of the scene: PCISPH, implicit viscosity, curvature-based diffusion (Eq. 8), Lucas-Washburn
/// absorption, no elasticity.
using logo_policies = policies<neighbor::uniform_grid, pressure::pcisph, viscosity::implicit, elasticity::none, diffusion::curvature_fick,
                               absorption::lucas_washburn>;

/// One letter of the logo.
struct logo_letter {
  std::vector<vec3> positions;  ///< particle positions at release, m
  std::size_t pigment = 0;      ///< pigment component it carries
  real release_time = 0;        ///< s
  bool released = false;        ///< already in the simulation
};

/// Figure 8: a logo falling letter by letter into solvent over paper (see the file comment).
struct logo_into_solvent {
  std::filesystem::path mask;            ///< logo PNG (dark = paint); examples/logo_into_solvent/logo.png
  real mask_threshold = real(0.5);       ///< ink value (1 - luminance) above which a pixel is paint, in [0, 1)
  real spacing = real(1.2e-3);           ///< particle spacing, m, in [1e-4, 0.01]
  real pool_width = real(0.070);         ///< tank inner extent along x, m (rounded to whole spacings)
  real pool_depth = real(0.018);         ///< tank inner extent along z, m (rounded to whole spacings)
  real solvent_height = real(0.010);     ///< solvent fill height above the paper, m
  real wall_height = real(0.024);        ///< side wall height above the paper, m
  std::size_t wall_layers = 2;           ///< side wall thickness, particles, in [2, 8]
  std::size_t paper_layers = 2;          ///< paper sheet thickness, particles, in [2, 8]
  real logo_width = real(0.060);         ///< width of the whole mask image in the scene, m (height follows its aspect)
  real letter_thickness = real(0.0094);  ///< slab thickness of each letter along z, m (at least one layer)
  real drop_gap = real(0.003);           ///< gap between a letter's lowest particle and the solvent top at release, m
  real drop_speed = 0;                   ///< downward speed at release, m/s, >= 0
  real release_interval = real(0.2);     ///< time between two letters, s, > 0
  std::size_t max_pigments = 4;          ///< pigment components K = min(letters, this), in [1, 8]
  real concentration = real(0.25);       ///< pigment mass fraction of the paint, in (0, 1]

  // Materials in the paper's numbers, mapped by table1::material() (see the file comment).
  table1::liquid paint_liquid = table1::logo_paint;      ///< the letters' paint
  table1::liquid solvent_liquid = table1::logo_solvent;  ///< the pool
  real capillary_radius = real(2.5e-4);                  ///< paper r_c, m (paper 2.5e-4)
  real paper_thickness = real(5e-3);                     ///< sheet thickness, m (pores hold porosity * thickness; see the file comment)
  real paper_porosity = real(0.5);                       ///< sheet void fraction

  std::vector<logo_letter> letters;  ///< filled by configure(): the letters in release order (left to right)

  /// Throws config_error naming the field for a value out of range.
  void validate() const {
    validate::in_range("logo.mask_threshold", mask_threshold, real(0), real(0.999));
    validate::in_range("logo.spacing", spacing, real(1e-4), real(0.01));
    validate::in_range("logo.pool_width", pool_width, 4 * spacing, real(10));
    validate::in_range("logo.pool_depth", pool_depth, 4 * spacing, real(10));
    validate::in_range("logo.solvent_height", solvent_height, 2 * spacing, real(10));
    validate::in_range("logo.wall_height", wall_height, solvent_height, real(10));
    validate::in_range("logo.wall_layers", wall_layers, std::size_t{2}, std::size_t{8});
    validate::in_range("logo.paper_layers", paper_layers, std::size_t{2}, std::size_t{8});
    validate::in_range("logo.logo_width", logo_width, 4 * spacing, pool_width);
    validate::in_range("logo.letter_thickness", letter_thickness, spacing, pool_depth);
    validate::in_range("logo.drop_gap", drop_gap, real(0), real(1));
    validate::in_range("logo.drop_speed", drop_speed, real(0), real(100));
    validate::in_range("logo.release_interval", release_interval, real(1e-4), real(100));
    validate::in_range("logo.max_pigments", max_pigments, std::size_t{1}, std::size_t{8});
    validate::in_range("logo.concentration", concentration, real(1e-6), real(1));
  }

  /// Tank inner extent along x, m (a whole number of spacings).
  [[nodiscard]] real width() const { return std::max(real(4), std::round(pool_width / spacing)) * spacing; }
  /// Tank inner extent along z, m (a whole number of spacings).
  [[nodiscard]] real depth() const { return std::max(real(4), std::round(pool_depth / spacing)) * spacing; }
  /// Number of pigment components K.
  [[nodiscard]] std::size_t pigment_count() const { return std::max<std::size_t>(1, std::min(letters.size(), max_pigments)); }

  /// The solvent (material 0): table1::material(solvent_liquid, spacing).
  [[nodiscard]] fluid_material solvent() const {
    fluid_material m = table1::material(solvent_liquid, spacing);
    m.name = "solvent";
    return m;
  }
  /// The paint (material 1): table1::material(paint_liquid, spacing), a viscous binder with letter 0's pigment.
  [[nodiscard]] fluid_material binder() const {
    fluid_material m = table1::material(paint_liquid, spacing);
    m.name = "binder";
    m.concentrations.assign(pigment_count(), real(0));
    if (!letters.empty()) m.concentrations[letters.front().pigment] = concentration;
    return m;
  }
  /// The sheet on the tank floor.
  [[nodiscard]] paper_material paper() const {
    paper_material p;
    p.name = "paper";
    p.capillary_radius = capillary_radius;
    p.thickness = paper_thickness;
    p.porosity = paper_porosity;
    return p;
  }

  /// Simulation box, m: the tank plus room for the letters above it and splashes.
  [[nodiscard]] aabb domain() const {
    const real s = spacing, w = static_cast<real>(wall_layers) * s, m = real(8) * s;
    real top = wall_height;
    for (const auto& l : letters)
      for (const vec3& p : l.positions) top = std::max(top, p.y());
    return {vec3(-w - m, -static_cast<real>(paper_layers) * s - m, -w - m), vec3(width() + w + m, top + m + real(0.01), depth() + w + m)};
  }

  /// Loads the mask, cuts it into letters and samples them on the particle lattice. Throws io_error for a
  /// missing or unreadable PNG, config_error for a mask without paint.
  void make_letters() {
    validate();
    const image img = io::read_png(mask);
    const std::size_t iw = img.width(), ih = img.height();
    std::vector<std::uint8_t> ink(iw * ih, 0);
    std::vector<std::uint8_t> column(iw, 0);
    for (std::size_t y = 0; y < ih; ++y)
      for (std::size_t x = 0; x < iw; ++x) {
        const rgba8 p = img.at(x, y);
        const double lum = (0.2126 * p.r + 0.7152 * p.g + 0.0722 * p.b) / 255.0;
        const double a = p.a / 255.0;
        if ((1.0 - lum) * a > static_cast<double>(mask_threshold)) {
          ink[y * iw + x] = 1;
          column[x] = 1;
        }
      }
    // Letters = runs of image columns holding ink.
    std::vector<int> letter_of(iw, -1);
    int n = -1;
    for (std::size_t x = 0; x < iw; ++x) {
      if (column[x] && (x == 0 || !column[x - 1])) ++n;
      if (column[x]) letter_of[x] = n;
    }
    if (n < 0)
      PAINTSPH_THROW config_error("logo.mask (" + mask.string() + ")", "no pixel above mask_threshold", "an image with dark letters");
    letters.assign(static_cast<std::size_t>(n + 1), {});
    const real s = spacing;
    const real pixel = logo_width / static_cast<real>(iw);
    const real height = pixel * static_cast<real>(ih);
    const real x0 = real(0.5) * (width() - logo_width);
    const real y0 = solvent_height + drop_gap;  // bottom of the image
    const auto layers = static_cast<std::size_t>(std::max(real(1), std::round(letter_thickness / s)));
    const real zc = real(0.5) * depth();
    const auto nx = static_cast<std::size_t>(std::floor(logo_width / s));
    const auto ny = static_cast<std::size_t>(std::floor(height / s));
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        const real u = (static_cast<real>(i) + real(0.5)) * s, v = (static_cast<real>(j) + real(0.5)) * s;  // from the image's bottom-left
        const auto px = std::min(iw - 1, static_cast<std::size_t>(u / pixel));
        const auto py = std::min(ih - 1, static_cast<std::size_t>((height - v) / pixel));
        if (!ink[py * iw + px] || letter_of[px] < 0) continue;
        auto& l = letters[static_cast<std::size_t>(letter_of[px])];
        for (std::size_t k = 0; k < layers; ++k)
          l.positions.emplace_back(x0 + u, y0 + v, zc + (static_cast<real>(k) - real(0.5) * static_cast<real>(layers - 1)) * s);
      }
    std::erase_if(letters, [](const logo_letter& l) { return l.positions.empty(); });  // a letter thinner than the spacing
    if (letters.empty())
      PAINTSPH_THROW config_error("logo.spacing", fmt::format("{} m", spacing),
                                  "a spacing fine enough to sample the letters of " + mask.string());
    for (std::size_t k = 0; k < letters.size(); ++k) {
      letters[k].pigment = k % std::min(letters.size(), max_pigments);
      letters[k].release_time = static_cast<real>(k) * release_interval;
      letters[k].released = false;
    }
  }

  /// Loads the letters (make_letters) and configures a builder with the tank, the paper floor, the solvent
  /// and letter 0 (material 0 = solvent, 1 = binder). Throws like make_letters().
  template <class P>
  simulation_builder<P>& configure(simulation_builder<P>& b) {
    make_letters();
    const real s = spacing, w = static_cast<real>(wall_layers) * s, pt = static_cast<real>(paper_layers) * s;
    const real W = width(), D = depth(), H = wall_height;
    simulation_settings st;
    st.spacing = s;
    st.domain = domain();
    st.max_dt = real(2e-3);
    b.settings(st).pigments(pigment_count());
    b.add_paper(paper(), shapes::box(vec3(-w, -pt, -w), vec3(W + w, 0, D + w)));
    b.add_wall(shapes::box(vec3(-w, 0, -w), vec3(0, H, D + w)));
    b.add_wall(shapes::box(vec3(W, 0, -w), vec3(W + w, H, D + w)));
    b.add_wall(shapes::box(vec3(0, 0, -w), vec3(W, H, 0)));
    b.add_wall(shapes::box(vec3(0, 0, D), vec3(W, H, D + w)));
    b.add_fluid(solvent(), shapes::box(vec3::Zero(), vec3(W, solvent_height, D)));
    b.add_fluid(binder(), shapes::points(letters.front().positions, "letter 0"), vec3(0, -drop_speed, 0));
    letters.front().released = true;
    return b;
  }

  /// Per-frame hook: adds every letter whose release time has come (sim.time() >= release_time) with its own
  /// pigment, and adds its contents to `totals` when given. Returns the number of particles added.
  template <class Sim>
  std::size_t release(Sim& sim, painting_totals* totals = nullptr) {
    std::size_t added = 0;
    const std::size_t k = sim.particles().pigment_count();
    for (auto& l : letters) {
      if (l.released || static_cast<double>(sim.time()) + 1e-9 < static_cast<double>(l.release_time)) continue;
      const std::size_t first = sim.add_particles(1, l.positions, vec3(0, -drop_speed, 0));
      auto& f = sim.particles();
      for (std::size_t i = first; i < f.size(); ++i) {
        const auto c = f.concentration(i);
        for (std::size_t q = 0; q < k; ++q) c[q] = q == l.pigment ? concentration : real(0);
      }
      if (totals) add_particles_to(sim, first, f.size(), *totals);
      added += f.size() - first;
      l.released = true;
    }
    return added;
  }

  /// Number of paint particles of all letters.
  [[nodiscard]] std::size_t paint_particles() const {
    std::size_t n = 0;
    for (const auto& l : letters) n += l.positions.size();
    return n;
  }

  /// Kubelka-Munk pigments, one per component: ultramarine, alizarin crimson, cadmium yellow, phthalo green,
  /// then burnt sienna, phthalo blue, quinacridone rose, ivory black.
  [[nodiscard]] std::vector<render::km_pigment> km_pigments() const {
    const render::km_pigment all[] = {render::pigments::ultramarine(),       render::pigments::alizarin_crimson(),
                                      render::pigments::cadmium_yellow(),    render::pigments::phthalo_green(),
                                      render::pigments::burnt_sienna(),      render::pigments::phthalo_blue(),
                                      render::pigments::quinacridone_rose(), render::pigments::ivory_black()};
    return {all, all + pigment_count()};
  }
};

/// The pigment the paper took up (the absorption policy's map, kg/m^2 per component) as a map2 laid out
/// like the map (node (iu, iv) = cell (iu, iv)), ready for render_painting. Empty (1 x 1, zero) before the
/// first sub-step creates the map.
template <class Sim>
[[nodiscard]] splat::map2 paper_pigment(const Sim& sim) {
  const absorption::paper_map& pm = sim.absorption_policy().map();
  const std::size_t k = std::max<std::size_t>(1, sim.particles().pigment_count());
  painting_view v;
  if (!pm.valid()) {
    v.grid.columns = v.grid.rows = 1;
    v.grid.cell = sim.settings().spacing;
    return splat::map2(v.plane(), k);
  }
  v.grid = pm.spec();
  splat::map2 out(v.plane(), k);
  const std::size_t kp = std::min(k, pm.pigment_count());
  for (int iv = 0; iv < pm.rows(); ++iv)
    for (int iu = 0; iu < pm.columns(); ++iu)
      for (std::size_t q = 0; q < kp; ++q)
        out.values()[out.index(iu, iv) * k + q] = pm.pigment()[pm.index(iu, iv) * pm.pigment_count() + q];
  return out;
}

/// A side view of a tank scene, looking along -z: pigment (Kubelka-Munk, the pigment amount along each line
/// of sight as the layer), the liquid as a grey tint of the background, walls dark grey and paper beige.
struct side_view_settings {
  vec3 lo = vec3::Zero();  ///< lower corner of the viewed (x, y) window, m; boundary particles are drawn only for z in [lo.z, hi.z]
  vec3 hi = vec3::Zero();  ///< upper corner, m (so a tank's front and back walls can be cut away)
  real pixel = 0;          ///< pixel edge, m (> 0)
  real support = 0;        ///< splat kernel support, m (> 0), e.g. the simulation's h
  /// KM layer thickness per pigment amount along the line of sight, m^2/kg.
  real thickness_scale = 1;
  real liquid_tint = real(0.25);             ///< background darkening where the liquid column is `full_liquid` deep, in [0, 1]
  real full_liquid = real(0.01);             ///< liquid depth along z for the full tint, m (> 0)
  std::vector<render::km_pigment> pigments;  ///< one per pigment component
};

/// Renders the side view (see side_view_settings). Throws config_error on a bad window or pigment count.
template <class Sim>
[[nodiscard]] image side_view(const Sim& sim, const side_view_settings& v) {
  validate::positive("side_view.pixel", v.pixel);
  validate::positive("side_view.support", v.support);
  const int cols = std::max(1, static_cast<int>(std::lround((v.hi.x() - v.lo.x()) / v.pixel)));
  const int rows = std::max(1, static_cast<int>(std::lround((v.hi.y() - v.lo.y()) / v.pixel)));
  splat::plane_spec ps;
  ps.origin = vec3(v.lo.x() + real(0.5) * v.pixel, v.hi.y() - real(0.5) * v.pixel, 0);
  ps.u_axis = vec3::UnitX();
  ps.v_axis = -vec3::UnitY();
  ps.spacing = v.pixel;
  ps.dims = {cols, rows};
  const particle_set& f = sim.particles();
  const std::size_t k = f.pigment_count();
  if (v.pigments.size() != k)
    PAINTSPH_THROW config_error("side_view.pigments", fmt::format("{} pigments", v.pigments.size()),
                                fmt::format("{} (the pigment count)", k));
  const std::size_t n = static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows);
  std::vector<real> load(f.size() * (k + 1));
  for (std::size_t i = 0; i < f.size(); ++i) {
    const real m = f.masses()[i];
    for (std::size_t q = 0; q < k; ++q) load[i * (k + 1) + q] = m * f.concentration(i)[q];
    load[i * (k + 1) + k] = m / sim.materials()[f.materials()[i]].rest_density;
  }
  splat::map2 map(ps, k + 1);
  if (!f.empty()) {
    splat::particle_source src;
    src.positions = f.positions();
    src.uniform_volume = 1;
    splat::splat_settings st;
    st.support = v.support;
    st.mode = splat::normalization::raw;
    splat::splat_to_plane(src, splat::field_view::multi(load, k + 1), st, map);
  }
  std::vector<real> pig(n * std::max<std::size_t>(k, 1), real(0)), tex(n, real(1));
  const auto mv = map.values();
  for (std::size_t p = 0; p < n; ++p) {
    for (std::size_t q = 0; q < k; ++q) pig[p * k + q] = std::max(real(0), mv[p * (k + 1) + q]);
    tex[p] = real(1) - v.liquid_tint * std::clamp(mv[p * (k + 1) + k] / v.full_liquid, real(0), real(1));
  }
  image img;
  if (k > 0) {
    render::km_settings km;
    km.pigments = v.pigments;
    km.paper = {real(0.96), real(0.96), real(0.97)};
    km.thickness_scale = v.thickness_scale;
    render::km_input in;
    in.width = static_cast<std::size_t>(cols);
    in.height = static_cast<std::size_t>(rows);
    in.layers.push_back(pig);
    in.paper_map = tex;
    img = render::kubelka_munk(in, km);
  } else {
    img = image(static_cast<std::size_t>(cols), static_cast<std::size_t>(rows), rgba8{245, 245, 247, 255});
  }
  // Boundary particles as solid squares of one spacing.
  const boundary_set& b = sim.boundary();
  const real half = real(0.5) * sim.settings().spacing;
  for (std::size_t q = 0; q < b.size(); ++q) {
    const vec3 x = b.positions[q];
    if (x.z() < v.lo.z() || x.z() > v.hi.z()) continue;
    const rgba8 c = b.kinds[q] == boundary_kind::paper ? rgba8{222, 208, 176, 255} : rgba8{96, 96, 104, 255};
    const int u0 = static_cast<int>(std::floor((x.x() - half - v.lo.x()) / v.pixel));
    const int u1 = static_cast<int>(std::ceil((x.x() + half - v.lo.x()) / v.pixel));
    const int r0 = static_cast<int>(std::floor((v.hi.y() - x.y() - half) / v.pixel));
    const int r1 = static_cast<int>(std::ceil((v.hi.y() - x.y() + half) / v.pixel));
    for (int r = std::max(r0, 0); r < std::min(r1, rows); ++r)
      for (int u = std::max(u0, 0); u < std::min(u1, cols); ++u) img.at(static_cast<std::size_t>(u), static_cast<std::size_t>(r)) = c;
  }
  return img;
}

}  // namespace scenes

PAINTSPH_NAMESPACE_END
