#pragma once
/// @file
/// scenes::watercolor_effects: one sheet with five panels side by side, each showing one watercolor effect as the
/// physics makes it (no display filter does any of it):
///
///  1. edge darkening: a drop of rose paint dries on sized paper (r_c = 0: it does not soak in); the solvent leaves
///     the free surface fastest at the thin rim and the pinned contact line is refilled from inside, so the pigment
///     ends in a ring (absorption/evaporation.hpp);
///  2. wet-on-wet: a drop of rose paint laid into a wash of clear water still standing on the paper; the pigment
///     diffuses into the wash (diffusion::fick) before both soak in: a soft, bleeding edge;
///  3. a bloom (backrun): a rose wash soaks into thin paper, which then dries from wet to damp
///     (absorption.paper_drying_rate); clear water dropped into it later lifts the wash's loose pigment
///     (absorption.lift_rate), soaks in and wicks outward, carrying that pigment with it (absorption.wick_transport):
///     a pale centre inside a dark, ragged rim;
///  4. granulation: ultramarine (a dense pigment, 2350 kg/m^3) on cold-press paper settles into the valleys of the
///     paper's height texture (absorption/granulation.hpp);
///  5. a glaze: a yellow stripe soaks in, the paper dries (lucas_washburn::dry_paper seals it as a dried layer), and
///     a rose stripe laid across it later lies on top: the crossing is rose over yellow composited by
///     Kubelka-Munk (a glaze, not a mix), and the rose wash moves nothing of the dried yellow.
///
/// Time line (events(), which the caller runs between frames, or before_frame()): at 0 the yellow stripe; at `dry_time` the paper dries
/// and panels 1-5 get their paint; at `bloom_time` the clear water of the bloom. The paper is 20 mm per panel, z in
/// [0, 20 mm].
///
/// Liquids are water-like (rho0 1000, gamma 0.0728 N/m, mu 1e-3 Pa s), with a flow viscosity nu raised to 1e-4 m^2/s
/// (1e-3 for the drying drop and the bloom's water, so that they stand as domes) because these SPH films have no
/// surface tension: at water's 1e-6 a thin film runs off the sheet. Paper: r_c = 1e-7 m, porosity 0.5, 5 mm thick (1
/// mm in the bloom's panel; scaled, like every scene's paper, so that a film soaks in within 0.3 s).
///
/// Policies (policies_type): PCISPH, implicit viscosity, no elasticity, Fick diffusion, lucas_washburn absorption.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "paintsph/absorption/granulation.hpp"
#include "paintsph/absorption/lucas_washburn.hpp"
#include "paintsph/builder.hpp"
#include "paintsph/diffusion/fick.hpp"
#include "paintsph/forces/implicit_viscosity.hpp"
#include "paintsph/neighbor/uniform_grid.hpp"
#include "paintsph/pressure/pcisph.hpp"
#include "paintsph/render/kubelka_munk.hpp"
#include "scenes/painting.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace scenes {

/// The five-panel watercolor sheet (see the file comment).
struct watercolor_effects {
  /// Policies the scene is made for.
  using policies_type = policies<neighbor::uniform_grid, pressure::pcisph, viscosity::implicit, elasticity::none, diffusion::fick,
                                 absorption::lucas_washburn>;

  /// The panels, left to right (+x).
  enum panel : std::uint8_t { edge_darkening = 0, wet_on_wet = 1, bloom = 2, granulation = 3, glaze = 4 };
  /// Number of panels.
  static constexpr std::size_t panel_count = 5;
  /// Materials in build order (indices into the simulation's materials).
  enum material : std::uint16_t { yellow = 0, drying_rose = 1, clear_water = 2, rose = 3, rose_wash = 4, ultramarine = 5, bloom_water = 6 };
  /// Pigments: 0 quinacridone rose, 1 ultramarine, 2 cadmium yellow.
  static constexpr std::size_t pigment_count = 3;

  real spacing = real(5e-4);           ///< particle spacing, m, in [2e-4, 2e-3]
  real panel_size = real(0.02);        ///< edge of one square panel, m, in [0.01, 0.1]
  real dry_time = real(0.5);           ///< when the paper dries and panels 1-5 get their paint, s, in [0.1, 10]
  real bloom_time = real(2);           ///< when the bloom's clear water lands, s, > dry_time
  real evaporation_rate = real(1e-3);  ///< the drying drop's evaporation rate, m/s, in (0, 0.01]
  real wash_diffusivity = real(5e-6);  ///< Fick D of every liquid, m^2/s (the wet-on-wet bleed), in [0, 1e-3]
  real paper_drying_rate =
      real(4e-4);  ///< the soaked-in liquid leaves the paper at this rate, m/s (absorption.paper_drying_rate), in [0, 0.01]

  /// Throws config_error naming the field when out of range.
  void validate() const {
    validate::in_range("watercolor_effects.spacing", spacing, real(2e-4), real(2e-3));
    validate::in_range("watercolor_effects.panel_size", panel_size, real(0.01), real(0.1));
    validate::in_range("watercolor_effects.dry_time", dry_time, real(0.1), real(10));
    validate::in_range("watercolor_effects.bloom_time", bloom_time, dry_time + real(0.1), real(20));
    validate::in_range("watercolor_effects.evaporation_rate", evaporation_rate, real(1e-6), real(0.01));
    validate::in_range("watercolor_effects.wash_diffusivity", wash_diffusivity, real(0), real(1e-3));
    validate::in_range("watercolor_effects.paper_drying_rate", paper_drying_rate, real(0), real(0.01));
  }

  /// Centre (x, z) of panel p on the paper, m.
  [[nodiscard]] vec2 centre(panel p) const { return vec2((static_cast<real>(p) + real(0.5)) * panel_size, real(0.5) * panel_size); }

  /// A water-like liquid with pigment concentrations `c` (rose, ultramarine, yellow) and flow viscosity nu (m^2/s).
  [[nodiscard]] fluid_material liquid(const std::string& name, const std::array<real, 3>& c, real nu = real(1e-4)) const {
    fluid_material m;
    m.name = name;
    m.kinematic_viscosity = nu;
    m.dynamic_viscosity = real(1e-3);
    m.surface_tension = real(0.0728);
    m.diffusivity = wash_diffusivity;
    m.concentrations.assign(c.begin(), c.end());
    return m;
  }

  /// The papers: watercolor paper 5 mm thick (panels 2 and 5); `sized`: with r_c = 0, it does not absorb (panel 1);
  /// `grained`: with a cold-press height texture of about 3 mm grain and +-30 um relief (panel 4); `thin`: 1 mm thick,
  /// which a one-layer wash saturates and the paper's drying then leaves damp (panel 3).
  [[nodiscard]] paper_material paper(bool sized, bool grained, bool thin = false) const {
    paper_material p;
    p.name = sized ? "sized paper" : grained ? "cold-press paper" : thin ? "thin watercolor paper" : "watercolor paper";
    p.capillary_radius = sized ? real(0) : real(1e-7);
    p.porosity = real(0.5);
    p.thickness = thin ? real(0.001) : real(0.005);
    if (grained) absorption::cold_press_height(p, 16, real(1e-3), real(3e-5), 7);
    return p;
  }

  /// Simulation settings: spacing, gravity, a domain with headroom over the sheet.
  [[nodiscard]] simulation_settings settings() const {
    simulation_settings s;
    s.spacing = spacing;
    s.max_dt = real(0.004);
    const real w = static_cast<real>(panel_count) * panel_size;
    s.domain = aabb{vec3(-4 * spacing, -8 * spacing, -4 * spacing), vec3(w + 4 * spacing, real(0.012), panel_size + 4 * spacing)};
    return s;
  }

  /// Absorption: granulation for ultramarine, wicking transport (blooms) everywhere; map cells of one spacing.
  [[nodiscard]] absorption::lucas_washburn::settings_type absorption_settings() const {
    absorption::lucas_washburn::settings_type a;
    a.map_cell = spacing;
    a.pigment_density = {0, real(2350), 0};
    a.granulation = 3;
    a.granulation_reach = 4;
    a.wick_transport = 1;
    a.paper_drying_rate = paper_drying_rate;
    a.lift_rate = 2;
    a.evaporation.contact_distance = real(1.5);  // the drying dome rests 1.3 spacings over the paper particles: pinned
    return a;
  }

  /// Kubelka-Munk settings for the three pigments; thickness scale: a layer of the glaze's yellow is one KM unit.
  [[nodiscard]] render::km_settings km_settings() const {
    render::km_settings k;
    k.pigments = {render::pigments::quinacridone_rose(), render::pigments::ultramarine(), render::pigments::cadmium_yellow()};
    k.paper = render::rgb{real(0.94), real(0.92), real(0.86)};
    k.thickness_scale = real(1) / (real(1000) * spacing * real(0.08));
    return k;
  }

  /// Adds the paper, the first stripe and every material (in `material` order) to a builder.
  void configure(simulation_builder<policies_type>& b) const {
    validate();
    const real s = spacing, w = panel_size, depth = -3 * s;
    b.settings(settings()).absorption(absorption_settings());
    b.add_paper(paper(true, false), shapes::box(vec3(0, depth, 0), vec3(w, 0, w)));
    b.add_paper(paper(false, false), shapes::box(vec3(w, depth, 0), vec3(2 * w, 0, w)));
    b.add_paper(paper(false, false, true), shapes::box(vec3(2 * w, depth, 0), vec3(3 * w, 0, w)));
    b.add_paper(paper(false, true), shapes::box(vec3(3 * w, depth, 0), vec3(4 * w, 0, w)));
    b.add_paper(paper(false, false), shapes::box(vec3(4 * w, depth, 0), vec3(5 * w, 0, w)));
    const vec2 g = centre(glaze);
    b.add_fluid(liquid("cadmium yellow", {0, 0, real(0.08)}), stripe(g, real(0.35) * w, real(0.12) * w, 1));
    fluid_material drying = liquid("drying rose", {real(0.05), 0, 0}, real(1e-3));
    drying.parameters.push_back({"evaporation_rate", evaporation_rate});
    // The later paint's materials, with no particles yet (events() adds them).
    for (fluid_material m :
         {drying, liquid("clear water", {0, 0, 0}), liquid("rose", {real(0.08), 0, 0}), liquid("rose wash", {real(0.04), 0, 0}),
          liquid("ultramarine", {0, real(0.06), 0}), liquid("bloom water", {0, 0, 0}, real(1e-3))})
      b.add_material(std::move(m));
  }

  /// A flat box of `layers` particle layers on the paper (lifted by `lift`, m), half-extents (hx, hz) around c, m.
  [[nodiscard]] shape stripe(const vec2& c, real hx, real hz, int layers, real lift = 0) const {
    return shapes::box(vec3(c.x() - hx, lift, c.y() - hz), vec3(c.x() + hx, lift + static_cast<real>(layers) * spacing, c.y() + hz));
  }
  /// A disc of radius r and `layers` layers on the paper around c (lifted by `lift`, m).
  [[nodiscard]] shape disc(const vec2& c, real r, int layers, real lift = 0) const {
    return shapes::cylinder(vec3(c.x(), lift, c.y()), r, static_cast<real>(layers) * spacing);
  }

  /// Runs the time line's events due in (from, to] s (the caller advances the simulation between them).
  template <class Sim>
  void events(Sim& sim, double from, double to) const {
    const auto due = [&](real t) { return static_cast<double>(t) > from && static_cast<double>(t) <= to; };
    const real w = panel_size;
    const auto add = [&](material m, const shape& sh) {
      const std::vector<vec3> pts = shapes::sample(sh, spacing);
      if (!pts.empty()) sim.add_particles(m, pts);
    };
    if (due(dry_time)) {
      sim.absorption_policy().dry_paper();
      const real r = real(0.15) * w;  // a ball resting on the sized paper slumps into a dome
      add(drying_rose, shapes::sphere(vec3(centre(edge_darkening).x(), r + spacing, centre(edge_darkening).y()), r));
      add(clear_water, disc(centre(wet_on_wet), real(0.35) * w, 1));
      add(rose, disc(centre(wet_on_wet), real(0.15) * w, 1, spacing));
      add(rose_wash, disc(centre(bloom), real(0.35) * w, 1));
      add(ultramarine, disc(centre(granulation), real(0.3) * w, 1));
      add(rose, stripe(centre(glaze), real(0.12) * w, real(0.35) * w, 1));
    }
    if (due(bloom_time)) add(bloom_water, disc(centre(bloom), real(0.2) * w, 6));
  }
  /// Before a frame of `frame_dt` s: runs the events due by the frame boundary nearest them, those in
  /// (until, time + frame_dt / 2] (`until` carries from call to call; -1 before the first), and adds the paint they
  /// brought in to `expected` (scenes/painting.hpp), so that conservation is checked against it.
  template <class Sim>
  void before_frame(Sim& sim, double frame_dt, double& until, painting_totals& expected) const {
    const std::size_t before = sim.particles().size();
    const double next = sim.time() + 0.5 * frame_dt;
    events(sim, until, next);
    until = next;
    add_particles_to(sim, before, sim.particles().size(), expected);
  }

  /// What each panel shows, measured on the paper map (active and dried layers).
  struct figures {
    double ring = 0;          ///< panel 1: rose in the outer 20% of the stain's radius / within 40% of it (> 1: edge darkening)
    double bleed = 0;         ///< panel 2: share of the rose found beyond its drop's edge + 1.5 spacings (wet-on-wet)
    double dry_bleed = 0;     ///< panel 5: share of the rose found beyond its stripe's edge + 1.5 spacings (wet-on-dry)
    double bloom_centre = 0;  ///< panel 3: rose within half the clear water's radius / the wash's mean over its disc
    double bloom_rim = 0;     ///< panel 3: the highest ring-averaged rose outside the clear water's radius / the wash mean
    double granulation = 0;   ///< panel 4: ultramarine per area over paper valleys / over peaks (stain cells)
    double glaze_under = 0;   ///< panel 5 crossing: yellow in the dried layer, kg/m^2
    double glaze_over = 0;    ///< panel 5 crossing: rose in the active layer, kg/m^2
    double glaze_mixed = 0;   ///< panel 5 crossing: rose in the dried layer plus yellow in the active one, kg/m^2
  };

  /// The figures of a simulation built by configure() (at the end of the time line).
  [[nodiscard]] figures measure(const absorption::paper_map& map) const {
    figures out;
    const real w = panel_size;
    const double cell = static_cast<double>(map.cell_size()), area = cell * cell;
    const auto cols = static_cast<std::size_t>(map.columns());
    const auto where = [&](std::size_t c) {
      return vec2(map.origin().x() + (static_cast<real>(c % cols) + real(0.5)) * map.cell_size(),
                  map.origin().y() + (static_cast<real>(c / cols) + real(0.5)) * map.cell_size());
    };
    const auto in_panel = [&](const vec2& x, panel p) { return std::floor(x.x() / w) == static_cast<real>(p); };
    const auto total = [&](std::size_t c, std::size_t k) {
      double sum = map.cell_pigment(c, k);
      for (std::size_t i = 0; i < map.dried_layers(); ++i) sum += map.dried_pigment(i, c, k);
      return sum;
    };
    // 1. The ring: radius from the area holding more than 2% of the peak, around the pigment's centroid.
    {
      double sum = 0, peak = 0;
      vec2 mid = vec2::Zero();
      for (std::size_t c = 0; c < map.cell_count(); ++c)
        if (in_panel(where(c), edge_darkening)) {
          const double a = total(c, 0);
          sum += a;
          mid += static_cast<real>(a) * where(c);
          peak = std::max(peak, a);
        }
      if (sum > 0) {
        mid /= static_cast<real>(sum);
        std::size_t covered = 0;
        for (std::size_t c = 0; c < map.cell_count(); ++c)
          covered += in_panel(where(c), edge_darkening) && total(c, 0) > 0.02 * peak ? 1 : 0;
        const double radius = std::sqrt(static_cast<double>(covered) * area / 3.141592653589793);
        double outer = 0, inner = 0;
        std::size_t n_outer = 0, n_inner = 0;
        for (std::size_t c = 0; c < map.cell_count(); ++c) {
          if (!in_panel(where(c), edge_darkening)) continue;
          const double d = static_cast<double>((where(c) - mid).norm()) / radius;
          if (d < 0.4) {
            inner += total(c, 0);
            ++n_inner;
          } else if (d >= 0.8 && d <= 1.0) {
            outer += total(c, 0);
            ++n_outer;
          }
        }
        if (n_inner > 0 && n_outer > 0 && inner > 0)
          out.ring = (outer / static_cast<double>(n_outer)) / (inner / static_cast<double>(n_inner));
      }
    }
    // 2 and 5: shares beyond the paint's edge.
    const double margin = 1.5 * static_cast<double>(spacing);
    double rose_all = 0, rose_out = 0, blue_all = 0, blue_out = 0;
    for (std::size_t c = 0; c < map.cell_count(); ++c) {
      const vec2 x = where(c);
      if (in_panel(x, wet_on_wet)) {
        const double a = total(c, 0);
        rose_all += a;
        if (static_cast<double>((x - centre(wet_on_wet)).norm()) > static_cast<double>(real(0.15) * w) + margin) rose_out += a;
      } else if (in_panel(x, glaze)) {
        const vec2 d = (x - centre(glaze)).cwiseAbs();
        const double a = map.cell_pigment(c, 0);
        blue_all += a;
        if (static_cast<double>(d.x()) > static_cast<double>(real(0.12) * w) + margin ||
            static_cast<double>(d.y()) > static_cast<double>(real(0.35) * w) + margin)
          blue_out += a;
      }
    }
    out.bleed = rose_all > 0 ? rose_out / rose_all : 0;
    out.dry_bleed = blue_all > 0 ? blue_out / blue_all : 0;
    // 3. The bloom: ring averages of the rose around the panel's centre, in bins of one cell.
    {
      const double r_water = static_cast<double>(real(0.2) * w), r_wash = static_cast<double>(real(0.35) * w);
      const auto bins = static_cast<std::size_t>(std::ceil(r_wash / cell)) + 1;
      std::vector<double> sum(bins, 0.0), count(bins, 0.0);
      double centre_sum = 0, centre_n = 0, wash_sum = 0, wash_n = 0;
      for (std::size_t c = 0; c < map.cell_count(); ++c) {
        const vec2 x = where(c);
        if (!in_panel(x, bloom)) continue;
        const double r = static_cast<double>((x - centre(bloom)).norm()), a = total(c, 0);
        if (r < r_wash) {
          wash_sum += a;
          ++wash_n;
          sum[static_cast<std::size_t>(r / cell)] += a;
          ++count[static_cast<std::size_t>(r / cell)];
        }
        if (r < 0.5 * r_water) {
          centre_sum += a;
          ++centre_n;
        }
      }
      const double wash = wash_n > 0 ? wash_sum / wash_n : 0;
      if (wash > 0 && centre_n > 0) {
        out.bloom_centre = centre_sum / centre_n / wash;
        for (std::size_t b = static_cast<std::size_t>(r_water / cell); b < bins; ++b)
          if (count[b] > 0) out.bloom_rim = std::max(out.bloom_rim, sum[b] / count[b] / wash);
      }
    }
    // 4. Granulation over the cells holding more than 5% of the peak.
    {
      const paper_material grained = paper(false, true);
      double peak = 0;
      for (std::size_t c = 0; c < map.cell_count(); ++c)
        if (in_panel(where(c), granulation)) peak = std::max(peak, total(c, 1));
      double valley = 0, top = 0;
      std::size_t nv = 0, np = 0;
      for (std::size_t c = 0; c < map.cell_count(); ++c) {
        const vec2 x = where(c);
        if (!in_panel(x, granulation) || !(total(c, 1) > 0.05 * peak)) continue;
        const real h = grained.height_at(x.x(), x.y());
        if (h < 0) {
          valley += total(c, 1);
          ++nv;
        } else if (h > 0) {
          top += total(c, 1);
          ++np;
        }
      }
      if (nv > 0 && np > 0 && top > 0) out.granulation = (valley / static_cast<double>(nv)) / (top / static_cast<double>(np));
    }
    // 5. The glaze's crossing (the central tenth of the panel).
    {
      double under = 0, over = 0, mixed = 0;
      std::size_t n = 0;
      for (std::size_t c = 0; c < map.cell_count(); ++c) {
        const vec2 d = (where(c) - centre(glaze)).cwiseAbs();
        if (!in_panel(where(c), glaze) || d.x() > real(0.1) * w || d.y() > real(0.1) * w) continue;
        ++n;
        over += map.cell_pigment(c, 0);
        mixed += map.cell_pigment(c, 2);
        if (map.dried_layers() > 0) {
          under += map.dried_pigment(0, c, 2);
          mixed += map.dried_pigment(0, c, 0);
        }
      }
      if (n > 0) {
        out.glaze_under = under / static_cast<double>(n);
        out.glaze_over = over / static_cast<double>(n);
        out.glaze_mixed = mixed / static_cast<double>(n);
      }
    }
    return out;
  }
};

}  // namespace scenes

PAINTSPH_NAMESPACE_END
