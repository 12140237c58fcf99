#pragma once
/// @file
/// scenes::flower: the watercolor flower of Lee et al. 2013, Figure 7. Petals, centre and leaves of
/// pigmented watercolor binder are seeded from an image mask onto absorbent paper; the flower head is
/// painted wet-in-wet onto a wash of clear solvent laid first, the leaves and stem wet-on-dry. The pigment
/// diffuses from the binder into the wash (soft, bleeding edges on the head, crisp ones on the leaves),
/// and the paper drinks both liquids, leaving a thin, flat stain.
///
/// The mask (examples/flower/flower_mask.png, drawn by examples/flower/make_flower.py) is an RGB image
/// whose pixels are classified by their nearest key colour (flower_key_colors()): rose = petal, yellow =
/// centre, green = leaf and stem, pale blue = wash only, white = dry paper. The wash is laid under every
/// pale blue, rose and yellow pixel. The image is resampled (nearest pixel) onto the particle lattice, so
/// any spacing works with the same file; shapes::image_mask turns each class into particles.
///
/// ## Table 1 mapped to SI: table1::material() (core/table1.hpp; docs/architecture.md, "Table 1 mapping")
///
/// mu_v (binder 10, solvent 5 Pa s) -> kinematic_viscosity 0.01 and 0.005 m^2/s, dynamic_viscosity 10 and 5 Pa s;
/// mu_e 0 (no elasticity policy); omega_D (0.038, 0.05) x 1e-6 m^3/s; gamma (0.028, 0.07275 N/m) as given; the
/// binder (r_c = 0) soaks in at table1::binder_absorbable_fraction = 0.9, the solvent fully. The one departure
/// from Table 1 is the sheet's r_c (below).
///
/// Absorption (Eq. 9) needs a dynamic viscosity mu of each liquid, which Table 1 does not list apart from
/// mu_v. We use mu = mu_v (Pa s) for both flow and absorption, which is what a Newtonian liquid has
/// (mu = rho0 nu). With r_c = 2.5e-4 m Eq. 9 gives d(l^2)/dt = gamma r_c / (2 mu) = 1.8e-6 m^2/s for the
/// solvent and 3.5e-7 m^2/s for the binder; a particle is absorbed at l = f s / porosity, so at s = 0.35 mm
/// the wash soaks in after about 0.2 s and the paint after about 0.8 s (0.4 s and 1.6 s at 0.5 mm): the
/// scene dries within the few seconds we simulate. The text's r_c = 2.5e-5 m would make it ten times
/// slower (tens of simulated seconds), so we take Table 1's value. Those times hold for a particle on dry
/// paper; the paper's front is shared (absorption::lucas_washburn), so the paint laid on the soaked wash
/// continues the wash's front, and Washburn's l^2 ~ t makes the two layers together take about 2.5 s at
/// 0.35 mm (5 s at 0.5 mm). The scene therefore uses r_c = 1e-3 m (the range's top, 4x Table 1's value):
/// a quarter of those times. Table 1's binder r_c = 0 would leave the
/// binder standing as a layer forever (our r_c belongs to the paper, not the liquid); a watercolor binder is
/// gum arabic in water, so 0.9 of it soaks in (table1::binder_absorbable_fraction) and the rest stays as residue.
///
/// Policies (flower::policies_type): PCISPH pressure, implicit viscosity (the explicit viscous limit
/// 0.015 h^2/nu is 7.5e-7 s at 0.35 mm spacing, 1,000 times below the force limit), no elasticity,
/// curvature_fick diffusion (Eq. 8), lucas_washburn absorption.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <type_traits>
#include <vector>

#include "paintsph/absorption/lucas_washburn.hpp"
#include "paintsph/builder.hpp"
#include "paintsph/core/image.hpp"
#include "paintsph/core/image_mask.hpp"
#include "paintsph/core/table1.hpp"
#include "paintsph/diffusion/curvature_fick.hpp"
#include "paintsph/forces/implicit_viscosity.hpp"
#include "paintsph/io/png.hpp"
#include "paintsph/neighbor/uniform_grid.hpp"
#include "paintsph/pressure/pcisph.hpp"
#include "paintsph/render/kubelka_munk.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace scenes {

/// What a mask pixel stands for.
enum class flower_class : std::uint8_t {
  paper = 0,   ///< dry paper, nothing seeded
  wash = 1,    ///< clear solvent only
  petal = 2,   ///< petal paint (on the wash)
  centre = 3,  ///< flower centre paint (on the wash)
  leaf = 4,    ///< leaf and stem paint (on dry paper)
};

/// Number of flower_class values.
inline constexpr std::size_t flower_class_count = 5;

/// The key colour of each class, indexed by flower_class (make_flower.py draws with exactly these).
[[nodiscard]] inline const std::array<rgba8, flower_class_count>& flower_key_colors() noexcept {
  static const std::array<rgba8, flower_class_count> keys{rgba8{255, 255, 255, 255}, rgba8{185, 215, 245, 255}, rgba8{214, 46, 92, 255},
                                                          rgba8{245, 190, 20, 255}, rgba8{60, 140, 50, 255}};
  return keys;
}

/// The class of one pixel: its nearest key colour (squared RGB distance); transparent pixels are paper.
[[nodiscard]] inline flower_class classify_flower_pixel(const rgba8& p) noexcept {
  if (p.a < 128) return flower_class::paper;
  const auto& keys = flower_key_colors();
  std::size_t best = 0;
  int best_d = 1 << 30;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const int dr = int{p.r} - int{keys[k].r}, dg = int{p.g} - int{keys[k].g}, db = int{p.b} - int{keys[k].b};
    const int d = dr * dr + dg * dg + db * db;
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  return static_cast<flower_class>(best);
}

/// The watercolor flower (Figure 7). Defaults are the small demo size; see the file comment for the model
/// and the parameter mapping.
struct flower {
  /// Policies the scene is made for: PCISPH, implicit viscosity, no elasticity, Eq. 8 diffusion, Eq. 9-10 absorption.
  using policies_type = policies<neighbor::uniform_grid, pressure::pcisph, viscosity::implicit, elasticity::none, diffusion::curvature_fick,
                                 absorption::lucas_washburn>;

  // --- geometry --------------------------------------------------------------------------------------
  std::filesystem::path mask;    ///< the mask PNG (examples/flower/flower_mask.png); required
  real spacing = real(3.5e-4);   ///< particle spacing, m, in [1e-5, 0.01] (the demo value)
  real size = real(0.04);        ///< edge of the square the mask covers on the paper, m, > 2 spacings
  real margin = real(0.004);     ///< paper beyond the mask on every side, m, >= 0
  std::size_t paper_layers = 3;  ///< paper thickness in particle layers, in [1, 8]
  std::size_t wash_layers = 1;   ///< solvent layers of the wash, in [0, 8]; 0 = paint everything wet-on-dry
  std::size_t paint_layers = 1;  ///< binder layers of the paint, in [1, 8]
  real drop_gap = real(0.5);     ///< gap between the wash (or paper) and the paint when seeded, spacings, in [0, 20]
  real drop_speed = real(0.05);  ///< downward speed of the paint when seeded, m/s, in [0, 10]
  bool absorbent = true;         ///< false: the same scene on a sealed, non-absorbing canvas (r_c = 0), for comparisons
  real gravity = real(9.81);     ///< |g|, m/s^2 (along -y), in [0, 100]

  // --- Table 1, as given (the paper's numbers; mapped by table1::material(), core/table1.hpp) ---------
  table1::liquid binder_liquid = table1::flower_binder;    ///< the paint's binder (pigments added per region)
  table1::liquid solvent_liquid = table1::flower_solvent;  ///< the wash
  real capillary_radius = real(1e-3);                      ///< paper r_c, m (Table 1 solvent: 2.5e-4; see the file comment)

  // --- mapping choices (not in the paper) ------------------------------------------------------------
  /// Scale of the implicit viscosity's coupling to the paper, in [0, 10]. 0.5 since the central viscosity
  /// (forces/viscosity.hpp): its lattice-calibrated factor couples walls about 1.4x more strongly than the
  /// old operator, and at 1 six of 579 paint particles still stood 0.38 mm high on the paper after 3 s
  /// (tests/scenes/flower_test.cpp; at 0.5 none do, as with the old operator at 1).
  real paper_friction = real(0.5);
  real max_diffusivity = real(2e-5);  ///< curvature_fick D_max, m^2/s
  real porosity = real(0.6);          ///< paper void fraction
  real paper_thickness = real(0.01);  ///< m: scaled up (real sheets: 0.2 mm) so the pores hold all the liquid of the scene
  real grain = real(0.3);             ///< paper grain: absorbency multipliers in [1 - grain, 1 + grain], in [0, 0.9]
  real grain_cell = real(1e-3);       ///< grain texture cell, m

  // --- pigments: 0 quinacridone rose, 1 ultramarine, 2 cadmium yellow (mass fractions) ---------------
  std::array<real, 3> petal_pigment{real(0.1), real(0), real(0)};       ///< petal paint concentrations
  std::array<real, 3> centre_pigment{real(0.02), real(0), real(0.12)};  ///< centre paint concentrations
  std::array<real, 3> leaf_pigment{real(0), real(0.06), real(0.09)};    ///< leaf paint (blue + yellow mix to green)

  /// Number of pigments (K).
  static constexpr std::size_t pigment_count = 3;

  /// Throws config_error naming the field when out of range.
  void validate() const {
    validate::in_range("flower.spacing", spacing, real(1e-5), real(0.01));
    validate::in_range("flower.size", size, 2 * spacing, real(10));
    validate::in_range("flower.margin", margin, real(0), real(10));
    validate::in_range("flower.paper_layers", paper_layers, std::size_t{1}, std::size_t{8});
    validate::in_range("flower.wash_layers", wash_layers, std::size_t{0}, std::size_t{8});
    validate::in_range("flower.paint_layers", paint_layers, std::size_t{1}, std::size_t{8});
    validate::in_range("flower.drop_gap", drop_gap, real(0), real(20));
    validate::in_range("flower.drop_speed", drop_speed, real(0), real(10));
    validate::in_range("flower.gravity", gravity, real(0), real(100));
    validate::in_range("flower.grain", grain, real(0), real(0.9));
    validate::in_range("flower.grain_cell", grain_cell, real(1e-6), real(1));
  }

  /// The solvent of the wash (Table 1 solvent).
  [[nodiscard]] fluid_material solvent() const {
    fluid_material m = table1::material(solvent_liquid, spacing);
    m.name = "watercolor solvent";
    m.concentrations.assign(pigment_count, real(0));
    return m;
  }

  /// Watercolor binder carrying pigment concentrations `c` (Table 1 binder).
  [[nodiscard]] fluid_material binder(const std::array<real, 3>& c, const std::string& name) const {
    fluid_material m = table1::material(binder_liquid, spacing);
    m.name = name;
    m.concentrations.assign(c.begin(), c.end());
    return m;
  }

  /// The sheet: watercolor paper with r_c from Table 1 and a deterministic grain, or a sealed canvas.
  [[nodiscard]] paper_material paper() const {
    paper_material p;
    p.name = absorbent ? "watercolor paper" : "sealed canvas";
    p.capillary_radius = absorbent ? capillary_radius : real(0);
    p.porosity = porosity;
    p.thickness = paper_thickness;
    if (grain > 0) {
      // A 16 x 16 tile of value noise from a fixed linear congruential sequence (reproducible everywhere).
      constexpr std::size_t n = 16;
      p.absorbency_columns = n;
      p.absorbency_cell = grain_cell;
      std::uint32_t state = 12345u;
      for (std::size_t k = 0; k < n * n; ++k) {
        state = state * 1664525u + 1013904223u;
        const real u = static_cast<real>(state >> 8) / real(16777216);  // [0, 1)
        p.absorbency.push_back(1 - grain + 2 * grain * u);
      }
    }
    return p;
  }

  /// Simulation settings: spacing, gravity and a domain with headroom over the paper.
  [[nodiscard]] simulation_settings settings() const {
    simulation_settings s;
    s.spacing = spacing;
    s.gravity = vec3(0, -gravity, 0);
    s.max_dt = real(0.004);
    const real half = size / 2 + margin;
    s.domain = aabb{
        vec3(-half - 4 * spacing, -static_cast<real>(paper_layers + 4) * spacing, -half - 4 * spacing),
        vec3(half + 4 * spacing, static_cast<real>(wash_layers + paint_layers + 12) * spacing + drop_gap * spacing, half + 4 * spacing)};
    return s;
  }

  /// Absorption settings (map cells of one spacing: the K-M image then has one pixel per particle column).
  [[nodiscard]] absorption::lucas_washburn::settings_type absorption_settings() const {
    absorption::lucas_washburn::settings_type a;
    a.map_cell = spacing;
    return a;
  }

  /// Diffusion settings.
  [[nodiscard]] diffusion::curvature_fick::settings_type diffusion_settings() const {
    diffusion::curvature_fick::settings_type d;
    d.max_diffusivity = max_diffusivity;
    return d;
  }

  /// Kubelka-Munk settings for the scene's pigments (0 quinacridone rose, 1 ultramarine, 2 cadmium yellow).
  /// The thickness scale makes `km_thickness` the layer thickness of a full petal's pigment (rho0 * paint
  /// thickness * the petal concentration, kg/m^2), so the picture looks the same at any spacing.
  [[nodiscard]] render::km_settings km_settings(real km_thickness = real(1.2)) const {
    render::km_settings k;
    k.pigments = {render::pigments::quinacridone_rose(), render::pigments::ultramarine(), render::pigments::cadmium_yellow()};
    k.paper = render::rgb{real(0.94), real(0.92), real(0.86)};
    const real amount = real(1000) * static_cast<real>(paint_layers) * spacing * petal_pigment[0];
    k.thickness_scale = amount > 0 ? km_thickness / amount : real(1);
    return k;
  }

  /// The mask resampled onto the particle lattice: n x n classes, row-major, row 0 at the image top (-z
  /// side of the sheet). n = round(size / spacing). Throws io_error when the mask cannot be read.
  [[nodiscard]] std::vector<flower_class> lattice_classes(std::size_t& n) const {
    const image img = io::read_png(mask);
    n = static_cast<std::size_t>(std::lround(size / spacing));
    std::vector<flower_class> cls(n * n, flower_class::paper);
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t i = 0; i < n; ++i) {
        const auto px = std::min(img.width() - 1, (2 * i + 1) * img.width() / (2 * n));
        const auto py = std::min(img.height() - 1, (2 * j + 1) * img.height() / (2 * n));
        cls[j * n + i] = classify_flower_pixel(img.at(px, py));
      }
    return cls;
  }

  /// Configures a builder: paper, wash and paint, materials, settings and (when the builder's policies
  /// are the scene's) the diffusion and absorption settings. Material order: 0 solvent, 1 petal,
  /// 2 centre, 3 leaf (a class with no pixel adds no material).
  template <class P>
  simulation_builder<P>& configure(simulation_builder<P>& b) const {
    validate();
    std::size_t n = 0;
    const std::vector<flower_class> cls = lattice_classes(n);
    const real s = spacing;
    const real half = size / 2;
    // Paper: its top surface is y = 0 (the lattice points sit at lo + (i + 1/2) s).
    const real pl = static_cast<real>(paper_layers) * s;
    b.settings(settings()).pigments(pigment_count);
    b.add_paper(paper(), shapes::box(vec3(-half - margin, -pl, -half - margin), vec3(half + margin, 0, half + margin)));
    if constexpr (std::is_same_v<typename P::absorption_type, absorption::lucas_washburn>) b.absorption(absorption_settings());
    if constexpr (std::is_same_v<typename P::viscosity_type, viscosity::implicit>) {
      viscosity::implicit::settings_type v;
      v.wall_friction = paper_friction;
      b.viscosity(v);
    }
    if constexpr (std::is_same_v<typename P::diffusion_type, diffusion::curvature_fick>) b.diffusion(diffusion_settings());

    // One image of the lattice per seeded layer kind, alpha = selected; image_mask does the placement.
    const auto layer = [&](auto select) {
      image img(n, n, rgba8{0, 0, 0, 0});
      for (std::size_t k = 0; k < n * n; ++k)
        if (select(cls[k])) img.at(k % n, k / n) = rgba8{0, 0, 0, 255};
      return img;
    };
    const auto wet = [](flower_class c) { return c == flower_class::wash || c == flower_class::petal || c == flower_class::centre; };
    shapes::image_mask_settings ms;
    ms.channel = shapes::mask_channel::alpha;
    ms.pixel_size = s;
    ms.origin = vec3(-half, 0, -half);
    const real wash_top = static_cast<real>(wash_layers) * s;
    if (wash_layers > 0) {
      const image w = layer(wet);
      ms.layers = wash_layers;
      if (shapes::image_mask_count(w, ms) > 0) b.add_fluid(solvent(), shapes::image_mask(w, ms, "flower wash"));
    }
    const vec3 v(0, -drop_speed, 0);
    const auto paint = [&](flower_class c, const std::array<real, 3>& pig, const char* name) {
      const image img = layer([c](flower_class x) { return x == c; });
      ms.layers = paint_layers;
      const bool on_wash = wash_layers > 0 && c != flower_class::leaf;
      ms.origin = vec3(-half, (on_wash ? wash_top : real(0)) + drop_gap * s, -half);
      if (shapes::image_mask_count(img, ms) > 0) b.add_fluid(binder(pig, name), shapes::image_mask(img, ms, name), v);
    };
    paint(flower_class::petal, petal_pigment, "petal paint");
    paint(flower_class::centre, centre_pigment, "centre paint");
    paint(flower_class::leaf, leaf_pigment, "leaf paint");
    return b;
  }
};

}  // namespace scenes

PAINTSPH_NAMESPACE_END
