#pragma once
/// @file
/// Particle-to-grid splatting: any per-particle field (pigment concentrations, density, velocity, ...)
/// interpolated with the SPH kernel onto a grid3 (3D nodes) or a map2 (a plane, e.g. the paper pigment map).
///
/// SPH interpolation of field A at a node x:   raw:     A(x) = sum_j V_j A_j W(x - x_j)
///                                             shepard: A(x) = sum_j V_j A_j W / sum_j V_j W
/// with V_j = m_j / rho_j. Raw of the density field is the SPH density sum_j m_j W; Shepard reproduces a
/// constant field exactly and is 0 where no particle reaches.
///
/// Gather form: nodes are processed in fixed blocks; each block reads the particles binned near it and
/// writes only its own nodes, in a fixed particle order. No atomics; bitwise identical for any thread count.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>

#include "paintsph/core/particle_set.hpp"
#include "paintsph/splat/grid.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace splat {

/// How splatted sums are normalised.
enum class normalization {
  shepard,  ///< divide by sum_j V_j W (partition of unity; exact for constant fields)
  raw,      ///< plain SPH sum sum_j V_j A_j W (what the SPH density sum is)
};

/// Which kernel weights the particles. 3D splats use the 3D kernel, plane splats its 2D form.
enum class kernel_kind {
  cubic_spline,  ///< Monaghan M4 over support h
  wendland_c2,   ///< Wendland C2 over support h
};

/// The particles to splat. Spans are read during the call only.
struct particle_source {
  std::span<const vec3> positions;     ///< m; non-finite positions are left out
  std::span<const real> masses;        ///< kg, one per particle (unused when uniform_volume > 0)
  std::span<const real> densities;     ///< kg/m^3, > 0 for every used particle (unused when uniform_volume > 0)
  real uniform_volume = 0;             ///< m^3; when > 0 every particle has this volume V_j instead of m_j / rho_j
  std::span<const std::uint8_t> skip;  ///< optional (empty = none): non-zero leaves the particle out (absorbed, ...)

  /// The positions, masses and densities of a particle set (V_j = m_j / rho_j; densities must be computed).
  [[nodiscard]] static particle_source of(const particle_set& set) noexcept {
    return {set.positions(), set.masses(), set.densities(), real(0), {}};
  }
  /// Throws config_error on mismatched span sizes or a bad uniform_volume.
  void validate() const;
};

/// A per-particle field: `components` values per particle, particle-major (like particle_set's concentrations).
struct field_view {
  std::span<const real> values;  ///< size = particles * components
  std::size_t components = 1;    ///< values per particle (>= 1)

  /// A scalar field (density, pressure, ...).
  [[nodiscard]] static field_view scalar(std::span<const real> v) noexcept { return {v, 1}; }
  /// K values per particle (e.g. particle_set::concentrations() with K = pigment_count()).
  [[nodiscard]] static field_view multi(std::span<const real> v, std::size_t k) noexcept { return {v, k}; }
  /// A vector field (velocities): 3 components per particle, zero copy.
  [[nodiscard]] static field_view vectors(std::span<const vec3> v) noexcept {
    return {std::span<const real>(v.empty() ? nullptr : v.data()->data(), v.size() * 3), 3};
  }
};

/// How to splat.
struct splat_settings {
  real support = 0;                                             ///< kernel support radius h, m (finite, > 0; typically 2 * spacing)
  kernel_kind kernel = kernel_kind::cubic_spline;               ///< weighting kernel
  normalization mode = normalization::shepard;                  ///< Shepard or raw sums
  real min_weight = real(1e-3);                                 ///< Shepard only: nodes with sum V W below this get 0 (dimensionless, >= 0)
  real plane_distance = std::numeric_limits<real>::infinity();  ///< plane splats only: particles farther than this from the plane are left
                                                                ///< out, m (> 0; inf = whole column)

  /// Throws config_error naming the field, value and valid range.
  void validate() const;
};

/// Splats `field` of `particles` onto the nodes of `out` (its spec and component count must already be set;
/// the values are overwritten). Throws config_error on bad settings or mismatched sizes
/// (field.components must equal out.components()).
void splat_to_grid(const particle_source& particles, const field_view& field, const splat_settings& settings, grid3& out);

/// Allocates a grid of `spec` with field.components values per node and splats into it.
[[nodiscard]] grid3 splat_to_grid(const particle_source& particles, const field_view& field, const grid_spec& spec,
                                  const splat_settings& settings);

/// Splats onto a plane with the 2D kernel of the in-plane distance (particles are projected along the
/// normal; only those within settings.plane_distance of the plane count). Raw sums are then amounts per
/// area (field unit * m): with the concentration field that is the pigment deposited per paper area.
void splat_to_plane(const particle_source& particles, const field_view& field, const splat_settings& settings, map2& out);

/// Allocates a map of `spec` with field.components values per node and splats into it.
[[nodiscard]] map2 splat_to_plane(const particle_source& particles, const field_view& field, const plane_spec& spec,
                                  const splat_settings& settings);

}  // namespace splat

PAINTSPH_NAMESPACE_END
