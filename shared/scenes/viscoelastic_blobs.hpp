#pragma once
/// @file
/// scenes::viscoelastic_blobs: the paper's Figure 5 (Lee et al. 2013): three paint blobs fall side by side
/// into a tray. Shared by examples/viscoelastic_comparison and bench/scenes/scene_runner.cpp (scene
/// "viscoelastic", at 6 mm).
///
///  - material 0, red, viscoelastic: the Jackson Pollock binder (mu_v = 80, mu_e = 1000; scenes::pollock_binder());
///  - material 1, green, viscous only: the same viscosity, no elasticity;
///  - material 2, yellow, basic: no elasticity and a thin viscosity (nu = 1e-4 m^2/s, 1/800 of the paint's; with
///    nu = 0 the splash leaves a one-particle film on the plate that never settles and drags the CFL step down).
///
/// The scene is made for viscoelastic_blobs_policies: viscosity::implicit, so the large viscosity does not force
/// the viscous time-step limit on the whole scene, and elasticity::von_mises (its settings, e.g.
/// gradient_correction, are the caller's: set them on the builder after configure()).

#include "paintsph/builder.hpp"
#include "paintsph/core/validate.hpp"
#include "paintsph/forces/elasticity.hpp"
#include "paintsph/forces/implicit_viscosity.hpp"
#include "scenes/scenes.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace scenes {

/// The policies of the viscoelastic comparison: PCISPH, implicit viscosity, von Mises viscoelasticity.
using viscoelastic_blobs_policies = policies<neighbor::uniform_grid, pressure::pcisph, viscosity::implicit, elasticity::von_mises>;

/// Three blobs (viscoelastic, viscous, basic) falling into a tray (see the file comment). Blob centres at
/// x = -gap, 0, gap; the tray floor's top face is y = 0. Defaults are the example's.
struct viscoelastic_blobs {
  real spacing = real(0.004);         ///< particle spacing, m, in [1e-4, 0.05] (the scene runner uses 0.006)
  real radius = real(0.025);          ///< blob radius, m, in [spacing, 1]
  real gap = real(0.075);             ///< distance between neighbouring blob centres along x, m, in [2 radius, 10]
  real drop = real(0.06);             ///< height of the blobs' lowest points above the tray floor, m, in [0, 10]
  real tray_half_depth = real(0.08);  ///< tray inner half-extent along z, m, in [radius, 10]
  real wall_layers = 4;               ///< tray wall thickness in spacings, in [2, 8]
  real max_dt = real(0.004);          ///< largest sub-step, s, in [1e-6, 1]
  real basic_viscosity = real(1e-4);  ///< kinematic viscosity of the basic (yellow) blob, m^2/s, in [0, 1]

  /// Throws config_error naming the first field out of range.
  void validate() const {
    validate::in_range("viscoelastic_blobs.spacing", spacing, real(1e-4), real(0.05));
    validate::in_range("viscoelastic_blobs.radius", radius, spacing, real(1));
    validate::in_range("viscoelastic_blobs.gap", gap, 2 * radius, real(10));
    validate::in_range("viscoelastic_blobs.drop", drop, real(0), real(10));
    validate::in_range("viscoelastic_blobs.tray_half_depth", tray_half_depth, radius, real(10));
    validate::in_range("viscoelastic_blobs.wall_layers", wall_layers, real(2), real(8));
    validate::in_range("viscoelastic_blobs.max_dt", max_dt, real(1e-6), real(1));
    validate::in_range("viscoelastic_blobs.basic_viscosity", basic_viscosity, real(0), real(1));
  }

  /// Tray inner half-width along x, 1.5 gap + 3 cm, m.
  [[nodiscard]] real half_width() const { return real(1.5) * gap + real(0.03); }
  /// Height of the blobs' tops at the start, drop + 2 radius (also the tray walls' height), m.
  [[nodiscard]] real top() const { return drop + 2 * radius; }

  /// Material 0 (red): the Pollock binder, nu = 0.08 m^2/s, mu_e = 1 m^2/s^2, von Mises yield.
  [[nodiscard]] fluid_material viscoelastic_material() const {
    fluid_material m = scenes::pollock_binder();
    m.name = "viscoelastic";
    return m;
  }
  /// Material 1 (green): the binder's viscosity without elasticity.
  [[nodiscard]] fluid_material viscous_material() const {
    fluid_material m = viscoelastic_material();
    m.name = "viscous";
    m.elasticity = 0;
    return m;
  }
  /// Material 2 (yellow): no elasticity, nu = basic_viscosity.
  [[nodiscard]] fluid_material basic_material() const {
    fluid_material m;
    m.name = "basic";
    m.kinematic_viscosity = basic_viscosity;
    return m;
  }

  /// Simulation settings: the spacing, max_dt and a domain 5 cm beyond the tray along x, 4 cm below its floor,
  /// 10 cm above the blobs' tops and 12 cm either side of the middle along z; drops of the thin (basic) blob
  /// that splash over the tray wall are removed once they fall out of it (remove_outside), instead of falling
  /// on at a growing speed that would shrink everyone's CFL step; the rest default.
  [[nodiscard]] simulation_settings settings() const {
    simulation_settings st;
    st.spacing = spacing;
    st.max_dt = max_dt;
    st.remove_outside = true;
    const real half = half_width();
    st.domain = aabb{vec3(-half - real(0.05), -real(0.04), -real(0.12)), vec3(half + real(0.05), top() + real(0.1), real(0.12))};
    return st;
  }

  /// Configures a builder: replaces its settings with settings(), adds the three blobs (materials 0, 1, 2 from
  /// left to right) and the tray. Validates first (config_error).
  template <class P>
  simulation_builder<P>& configure(simulation_builder<P>& b) const {
    validate();
    const real half = half_width();
    b.settings(settings())
        .add_fluid(viscoelastic_material(), shapes::sphere(vec3(-gap, drop + radius, 0), radius))
        .add_fluid(viscous_material(), shapes::sphere(vec3(0, drop + radius, 0), radius))
        .add_fluid(basic_material(), shapes::sphere(vec3(gap, drop + radius, 0), radius))
        .add_wall(shapes::container(vec3(-half, 0, -tray_half_depth), vec3(half, top(), tray_half_depth), wall_layers * spacing));
    return b;
  }
};

}  // namespace scenes

PAINTSPH_NAMESPACE_END
