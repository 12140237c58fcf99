#pragma once
/// @file
/// Material descriptions with SI units. Every field has a documented unit and valid range; validate()
/// throws config_error naming the field, the value and the range.

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "paintsph/core/validate.hpp"

PAINTSPH_NAMESPACE_BEGIN

/// A liquid: paint binder (pigment carrier) or solvent.
///
/// Viscosity appears twice on purpose. `kinematic_viscosity` (nu, m^2/s) drives the SPH momentum
/// equation; `dynamic_viscosity` (mu, Pa s) drives paper absorption (Lucas-Washburn, Eq. 9). For a
/// Newtonian liquid mu = rho0 * nu. The paper's mu_v is a dynamic viscosity (its Eq. 4 carries
/// m / (rho_i rho_j)): table1::material() (core/table1.hpp) sets nu = mu_v / rho0 and mu = mu_v. They are
/// separate fields so that a flow viscosity raised for the resolution (table1::viscosity_floor) does not
/// change how fast the liquid soaks into paper.
struct fluid_material {
  std::string name = "water";             ///< label for reports and file output
  real rest_density = 1000;               ///< rho0, kg/m^3, in [1, 1e5]
  real kinematic_viscosity = real(1e-6);  ///< nu, m^2/s, in [0, 1e3]
  real elasticity = 0;                    ///< mu_e of Eq. 5, m^2/s^2 (a shear-wave speed squared), in [0, 1e7]; > 0 marks binder
  real yield_strain = real(0.1);          ///< von Mises yield point gamma (Eq. A.6), dimensionless, in [0, 1e3]
  real elastic_decay = 1;                 ///< plastic flow rate alpha (Eq. A.6), 1/s, in [0, 1e6]
  real diffusivity = real(1e-9);          ///< Fick D for constant-diffusivity policies, m^2/s, in [0, 1]
  real diffusivity_weight = 0;            ///< omega_D of Eq. 8 (curvature-based D = omega_D kappa), m^3/s, in [0, 1]
  real surface_tension = real(0.0728);    ///< gamma, N/m, in [0, 1]
  real dynamic_viscosity = real(1e-3);    ///< mu for absorption, Pa s, in [1e-6, 1e6]
  real absorbable_fraction = 1;           ///< share of the liquid volume paper can absorb, dimensionless, in [0, 1]; the
                                          ///< rest (binder) stays on the sheet as residue (absorption/lucas_washburn.hpp)
  std::vector<real> concentrations;       ///< initial pigment concentrations, one per pigment, each in [0, 1]

  /// Throws config_error for any field out of range; `where` prefixes field names (e.g. "fluid[0]").
  void validate(const std::string& where) const {
    validate::in_range(where + ".rest_density", rest_density, real(1), real(1e5));
    validate::in_range(where + ".kinematic_viscosity", kinematic_viscosity, real(0), real(1e3));
    validate::in_range(where + ".elasticity", elasticity, real(0), real(1e7));
    validate::in_range(where + ".yield_strain", yield_strain, real(0), real(1e3));
    validate::in_range(where + ".elastic_decay", elastic_decay, real(0), real(1e6));
    validate::in_range(where + ".diffusivity", diffusivity, real(0), real(1));
    validate::in_range(where + ".diffusivity_weight", diffusivity_weight, real(0), real(1));
    validate::in_range(where + ".surface_tension", surface_tension, real(0), real(1));
    validate::in_range(where + ".dynamic_viscosity", dynamic_viscosity, real(1e-6), real(1e6));
    validate::in_range(where + ".absorbable_fraction", absorbable_fraction, real(0), real(1));
    for (std::size_t k = 0; k < concentrations.size(); ++k)
      validate::in_range(where + ".concentrations[" + std::to_string(k) + "]", concentrations[k], real(0), real(1));
  }
};

/// An absorbing sheet: paper or canvas (Lucas-Washburn, Eq. 9-10).
struct paper_material {
  std::string name = "paper";          ///< label
  real capillary_radius = real(1e-6);  ///< r_c, m, in [0, 1e-3]; 0 means the sheet absorbs nothing (canvas, sealed)
  real slip = 0;                       ///< slip length epsilon of Eq. 9, m, in [0, 1e-3]
  real contact_angle = 0;              ///< theta, rad, in [0, pi/2]
  real thickness = real(2e-4);         ///< sheet thickness, m, in (0, 0.1]
  real porosity = real(0.5);           ///< void fraction, dimensionless, in (0, 1]
  /// Optional absorbency texture: multipliers of the absorption rate d(l^2)/dt, dimensionless, each in
  /// [0, 10] (0 = a sealed spot). Row-major, `absorbency_columns` values per row along +x, rows along +z,
  /// tiled over the sheet with period (columns, rows) * absorbency_cell from the world origin. Empty = 1
  /// everywhere (uniform sheet).
  std::vector<real> absorbency;
  std::size_t absorbency_columns = 0;  ///< texture cells along x, in [1, 1e6] when the texture is used (its size a multiple of it)
  real absorbency_cell = real(1e-3);   ///< edge of one texture cell, m, in [1e-6, 1]

  /// The texture multiplier at world position (x, z), m (1 without a texture; nearest cell, tiled).
  [[nodiscard]] real absorbency_at(real x, real z) const noexcept {
    if (absorbency.empty() || absorbency_columns == 0) return real(1);
    const auto cols = static_cast<std::ptrdiff_t>(absorbency_columns);
    const auto rows = static_cast<std::ptrdiff_t>(absorbency.size() / absorbency_columns);
    const auto wrap = [](real t, std::ptrdiff_t n) {
      if (!std::isfinite(t)) return std::ptrdiff_t{0};
      const auto c = static_cast<std::ptrdiff_t>(std::floor(std::fmod(static_cast<double>(t), static_cast<double>(n))));
      return ((c % n) + n) % n;
    };
    const std::ptrdiff_t iu = wrap(x / absorbency_cell, cols), iv = wrap(z / absorbency_cell, rows);
    return absorbency[static_cast<std::size_t>(iv * cols + iu)];
  }

  /// Throws config_error for any field out of range.
  void validate(const std::string& where) const {
    validate::in_range(where + ".capillary_radius", capillary_radius, real(0), real(1e-3));
    validate::in_range(where + ".slip", slip, real(0), real(1e-3));
    validate::in_range(where + ".contact_angle", contact_angle, real(0), real(1.5707964));
    validate::in_range(where + ".thickness", thickness, real(1e-7), real(0.1));
    validate::in_range(where + ".porosity", porosity, real(1e-3), real(1));
    validate::in_range(where + ".absorbency_cell", absorbency_cell, real(1e-6), real(1));
    if (!absorbency.empty()) {
      validate::in_range(where + ".absorbency_columns", absorbency_columns, std::size_t{1}, std::size_t{1000000});
      if (absorbency_columns > 0 && absorbency.size() % absorbency_columns != 0)  // (0 was rejected above)
        validate::reject(config_error(where + ".absorbency", fmt::format("{} values", absorbency.size()),
                                      fmt::format("a multiple of absorbency_columns = {} values", absorbency_columns)));
      for (std::size_t k = 0; k < absorbency.size(); ++k)
        validate::in_range(where + ".absorbency[" + std::to_string(k) + "]", absorbency[k], real(0), real(10));
    }
  }
};

PAINTSPH_NAMESPACE_END
