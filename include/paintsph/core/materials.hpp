#pragma once
/// @file
/// Material descriptions with SI units. Every field has a documented unit and valid range; validate()
/// throws config_error naming the field, the value and the range.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "paintsph/core/validate.hpp"

PAINTSPH_NAMESPACE_BEGIN

/// A per-material parameter that a policy declares: a policy with a static member `material_parameters()` returning
/// a list of these (a std::array or std::vector) has each declared value checked and filled in on every fluid
/// material by build() (docs/writing_a_policy.md, "Per-material parameters").
struct material_parameter_spec {
  std::string_view name;   ///< unique among the bundle's policies, e.g. "wind_coupling"
  real default_value = 0;  ///< the value of a material that leaves the parameter out, in [min, max]
  real min = 0;            ///< smallest valid value, in the parameter's unit
  real max = 0;            ///< largest valid value, in the parameter's unit
  std::string_view unit;   ///< the unit, for error messages, e.g. "1/s"
};

/// A value of a declared per-material parameter, set on a fluid_material.
struct material_parameter {
  std::string name;  ///< a name declared by a policy of the bundle
  real value = 0;    ///< in the declared unit and range
};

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
  /// Values of the per-material parameters that the bundle's policies declare (material_parameter_spec), by name.
  /// build() rejects a name no policy declares or a value out of its range, and adds each declared parameter left
  /// out at its default, so after build() every declared parameter is present.
  std::vector<material_parameter> parameters;

  /// Value of the per-material parameter `parameter_name`, or `fallback` when this material does not hold it.
  [[nodiscard]] real parameter(std::string_view parameter_name, real fallback = 0) const noexcept {
    for (const material_parameter& p : parameters)
      if (p.name == parameter_name) return p.value;
    return fallback;
  }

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
    for (std::size_t k = 0; k < parameters.size(); ++k) {
      const std::string at = where + ".parameters[" + std::to_string(k) + "]";
      if (parameters[k].name.empty()) validate::reject(config_error(at + ".name", "\"\"", "the name of a declared parameter"));
      for (std::size_t q = 0; q < k; ++q)
        if (parameters[q].name == parameters[k].name)
          validate::reject(config_error(at + ".name", parameters[k].name, "a name set once per material"));
    }
  }
};

namespace detail {

/// Appends the per-material parameters policy P declares (its static material_parameters(), optional) to `specs`.
template <class P>
void collect_material_parameters(std::vector<material_parameter_spec>& specs) {
  if constexpr (requires { P::material_parameters(); })
    for (const material_parameter_spec& s : P::material_parameters()) specs.push_back(s);
}

/// Checks the declarations: non-empty names, each declared once in the bundle, min <= default <= max, finite.
inline void validate_parameter_specs(std::span<const material_parameter_spec> specs) {
  for (std::size_t k = 0; k < specs.size(); ++k) {
    const material_parameter_spec& s = specs[k];
    const std::string at = fmt::format("material_parameters[{}] ({})", k, s.name);
    if (s.name.empty()) validate::reject(config_error(at + ".name", "\"\"", "a non-empty name"));
    for (std::size_t q = 0; q < k; ++q)
      if (specs[q].name == s.name) validate::reject(config_error(at + ".name", std::string(s.name), "a name declared once in the bundle"));
    if (!(std::isfinite(s.min) && std::isfinite(s.max) && s.min <= s.default_value && s.default_value <= s.max))
      validate::reject(
          config_error(at, fmt::format("min {}, default {}, max {}", s.min, s.default_value, s.max), "finite, min <= default <= max"));
  }
}

/// Checks the parameters `m` sets against the declarations `specs` (each one declared, in its range) and appends
/// each declared parameter it leaves out, at its default. `where` prefixes field names ("fluid[0]").
inline void resolve_material_parameters(fluid_material& m, std::span<const material_parameter_spec> specs, const std::string& where) {
  for (std::size_t k = 0; k < m.parameters.size(); ++k) {
    const material_parameter& p = m.parameters[k];
    const material_parameter_spec* spec = nullptr;
    for (const material_parameter_spec& s : specs)
      if (s.name == p.name) spec = &s;
    if (spec == nullptr) {
      std::string declared;
      for (const material_parameter_spec& s : specs) declared += (declared.empty() ? "" : ", ") + std::string(s.name);
      validate::reject(config_error(where + ".parameters[" + std::to_string(k) + "].name", p.name,
                                    declared.empty() ? "none: no policy of the bundle declares a per-material parameter"
                                                     : "a parameter a policy of the bundle declares: " + declared));
      continue;
    }
    if (!(std::isfinite(p.value) && p.value >= spec->min && p.value <= spec->max))
      validate::reject(config_error(where + ".parameters." + p.name, fmt::format("{}", p.value),
                                    fmt::format("a finite value in [{}, {}] {}", spec->min, spec->max, spec->unit)));
  }
  for (const material_parameter_spec& s : specs)
    if (std::none_of(m.parameters.begin(), m.parameters.end(), [&](const material_parameter& p) { return p.name == s.name; }))
      m.parameters.push_back({std::string(s.name), s.default_value});
}

}  // namespace detail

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

  /// Optional height texture of the surface grain: the height of the top surface above (> 0, a peak) or below (< 0, a
  /// valley) the sheet's mean surface, m, each in [-1e-3, 1e-3]. Laid out and tiled like `absorbency` (row-major,
  /// `height_columns` values per row along +x, period (columns, rows) * height_cell from the world origin), on its
  /// own grid. Empty = flat. Only granulation reads it (absorption::lucas_washburn, absorption/granulation.hpp); the
  /// sheet's contact surface stays flat.
  std::vector<real> height;
  std::size_t height_columns = 0;  ///< height texture cells along x, in [1, 1e6] when the texture is used (its size a multiple of it)
  real height_cell = real(1e-3);   ///< edge of one height texture cell, m, in [1e-6, 1]

  /// The texture multiplier at world position (x, z), m (1 without a texture; nearest cell, tiled).
  [[nodiscard]] real absorbency_at(real x, real z) const noexcept {
    return tiled_at(absorbency, absorbency_columns, absorbency_cell, x, z, 1);
  }
  /// The surface height at world position (x, z), m, relative to the mean surface (0 without a texture; nearest cell,
  /// tiled).
  [[nodiscard]] real height_at(real x, real z) const noexcept { return tiled_at(height, height_columns, height_cell, x, z, 0); }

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
    validate::in_range(where + ".height_cell", height_cell, real(1e-6), real(1));
    if (!height.empty()) {
      validate::in_range(where + ".height_columns", height_columns, std::size_t{1}, std::size_t{1000000});
      if (height_columns > 0 && height.size() % height_columns != 0)  // (0 was rejected above)
        validate::reject(config_error(where + ".height", fmt::format("{} values", height.size()),
                                      fmt::format("a multiple of height_columns = {} values", height_columns)));
      for (std::size_t k = 0; k < height.size(); ++k)
        validate::in_range(where + ".height[" + std::to_string(k) + "]", height[k], real(-1e-3), real(1e-3));
    }
  }

 private:
  // The value of a tiled texture (row-major, `columns` per row, cells of edge `cell`) at world (x, z), nearest cell;
  // `fallback` without a texture.
  [[nodiscard]] static real tiled_at(const std::vector<real>& values, std::size_t columns, real cell, real x, real z,
                                     real fallback) noexcept {
    if (values.empty() || columns == 0) return fallback;
    const auto cols = static_cast<std::ptrdiff_t>(columns);
    const auto rows = static_cast<std::ptrdiff_t>(values.size() / columns);
    const auto wrap = [](real t, std::ptrdiff_t n) {
      if (!std::isfinite(t)) return std::ptrdiff_t{0};
      const auto c = static_cast<std::ptrdiff_t>(std::floor(std::fmod(static_cast<double>(t), static_cast<double>(n))));
      return ((c % n) + n) % n;
    };
    const std::ptrdiff_t iu = wrap(x / cell, cols), iv = wrap(z / cell, rows);
    return values[static_cast<std::size_t>(iv * cols + iu)];
  }
};

PAINTSPH_NAMESPACE_END
