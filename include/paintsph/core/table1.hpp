#pragma once
/// @file
/// table1: the liquids of Lee et al. 2013 (Table 1 and the Figure 8 text) in the paper's own numbers, and the
/// one mapping from those numbers to the SI fields of fluid_material that every scene uses.
///
/// The paper prints mu_v, mu_e, omega_D, r_c and gamma without units. The mapping (docs/architecture.md,
/// "Table 1 mapping"):
/// - mu_v is a dynamic viscosity, Pa s. Eq. 4 discretises mu_v lap u as mu_v sum_j m (u_j - u_i)/(rho_i rho_j)
///   lap W, which is (mu_v / rho) lap u: the 1/rho of a dynamic viscosity is inside the sum (Eq. 2 writes
///   mu_v lap u without it; the discretisation decides). So kinematic_viscosity = mu_v / rho0 and
///   dynamic_viscosity (Lucas-Washburn, Eq. 9) = mu_v: one Newtonian liquid, the same mu for flow and absorption.
/// - mu_e is a shear modulus, Pa, by the same reading of Eq. 5 (m / (rho_i rho_j)): elasticity = mu_e / rho0,
///   m^2/s^2 (a shear-wave speed squared).
/// - omega_D is Eq. 8's weight in cm^3/s: omega_unit = 1e-6 m^3/s (D = omega_D kappa with kappa in 1/m).
///   Read as m^3/s the printed values give D ~ 1-50 m^2/s at millimetre fronts, which mixes colours across a
///   canvas in milliseconds while Figures 6-8 keep them apart; in cm^3/s they give D ~ 1e-6-5e-5 m^2/s at the
///   curvatures of a millimetre lattice (the Pollock binder's 0.001: ~1e-7), so pigment spreads millimetres per
///   second in a watercolour and stays put in thick acrylic, as the figures show.
/// - r_c is in metres as printed (2.5e-4 m; the Figure 7 text says 2.5e-5). A liquid's r_c > 0 marks it as one
///   the paper absorbs (absorbable_fraction 1). In this library r_c belongs to the sheet (paper_material), so the
///   sheet under a scene takes the largest r_c of its liquids (sheet_capillary_radius()). A binder (r_c = 0)
///   soaks in with absorbable_fraction = binder_absorbable_fraction (0.9): a watercolour binder is gum arabic
///   dissolved in water, and its water enters the paper while the gum (about a tenth) stays on the surface;
///   read literally (nothing of it soaks in) a watercolour painting would never dry.
/// - gamma is N/m as printed (water's 0.0728 is SI).
/// - rest_density 1000 kg/m^3 for every liquid (the paper gives none).
/// - A liquid the paper gives no mu_v for (the Figure 8 solvent) is water: mu_v = 1e-3 Pa s.
/// - The flow viscosity is at least the resolution floor nu_floor = 0.75 s sqrt(g s) (s the particle spacing,
///   g = 9.81 m/s^2) when material() is given the spacing: the particle Reynolds number sqrt(g s) s / nu of the
///   lattice settling under gravity stays <= 4/3. Water's 1e-6 m^2/s is far below what particles of a millimetre
///   resolve (scenes.hpp): the floor is 9.7e-5 m^2/s at 1.2 mm (the logo), 2.2e-5 at 0.5 mm, 7.5e-4 at 5 mm.
///   Every Table 1 value lies above the floor at the spacings its scene runs at; only water is raised.

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <string>

#include "paintsph/core/materials.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace table1 {

/// One liquid in the paper's numbers (see the file comment for their units).
struct liquid {
  const char* name = "";  ///< the paper's label
  real mu_v = 0;          ///< viscosity, Pa s (dynamic)
  real mu_e = 0;          ///< elasticity, Pa (a shear modulus); 0 = viscous only
  real omega_d = 0;       ///< diffusivity weight of Eq. 8, in units of omega_unit
  real r_c = 0;           ///< capillary radius of Eq. 9, m; 0 = the paper does not absorb this liquid
  real gamma = 0;         ///< surface tension, N/m
};

/// Figure 6 (Table 1): the Jackson Pollock binder.
inline constexpr liquid pollock_binder{"Jackson Pollock binder", 80, 1000, real(0.001), 0, real(0.028)};
/// Figure 7 (Table 1): the flower's binder.
inline constexpr liquid flower_binder{"flower binder", 10, 0, real(0.038), 0, real(0.028)};
/// Figure 7 (Table 1): the flower's solvent.
inline constexpr liquid flower_solvent{"flower solvent", 5, 0, real(0.05), real(2.5e-4), real(0.07275)};
/// Figure 8 (text): the logo's paints, "only viscous force, mu_v = 40", omega_D 0.002 for the binder.
inline constexpr liquid logo_paint{"logo paint", 40, 0, real(0.002), 0, real(0.028)};
/// Figure 8 (text): the logo's solvent, omega_D 0.01, r_c 2.5e-4; no mu_v given, so water's 1e-3 Pa s.
inline constexpr liquid logo_solvent{"logo solvent", real(1e-3), 0, real(0.01), real(2.5e-4), real(0.07275)};

/// The SI value of one paper unit of omega_D, m^3/s.
inline constexpr real omega_unit = real(1e-6);
/// Rest density of every Table 1 liquid, kg/m^3.
inline constexpr real rest_density = 1000;
/// Share of a binder (r_c = 0) that soaks into absorbing paper, dimensionless.
inline constexpr real binder_absorbable_fraction = real(0.9);

/// The resolution floor of the flow viscosity at particle spacing `spacing` (m), m^2/s (file comment).
[[nodiscard]] inline real viscosity_floor(real spacing) noexcept {
  return spacing > 0 ? real(0.75) * spacing * std::sqrt(real(9.81) * spacing) : real(0);
}

/// The fluid_material of a Table 1 liquid under the mapping of the file comment, for particles of `spacing`
/// (m; 0 = no viscosity floor). Pigment concentrations and the plasticity parameters (yield_strain,
/// elastic_decay: not in the paper) keep fluid_material's defaults.
[[nodiscard]] inline fluid_material material(const liquid& l, real spacing = 0) {
  fluid_material m;
  m.name = l.name;
  m.rest_density = rest_density;
  m.kinematic_viscosity = std::max(l.mu_v / rest_density, viscosity_floor(spacing));
  m.dynamic_viscosity = l.mu_v;
  m.elasticity = l.mu_e / rest_density;
  m.diffusivity_weight = l.omega_d * omega_unit;
  m.surface_tension = l.gamma;
  m.absorbable_fraction = l.r_c > 0 ? real(1) : binder_absorbable_fraction;
  return m;
}

/// The capillary radius of the sheet under a scene with these liquids: the largest r_c among them, m.
[[nodiscard]] inline real sheet_capillary_radius(std::initializer_list<liquid> liquids) noexcept {
  real r = 0;
  for (const liquid& l : liquids) r = std::max(r, l.r_c);
  return r;
}

}  // namespace table1

PAINTSPH_NAMESPACE_END
