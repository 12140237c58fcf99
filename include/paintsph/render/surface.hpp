#pragma once
/// @file
/// Liquid surface reconstruction: the Zhu–Bridson (2005) implicit surface, Lee et al. 2013 Eq. 11,
///   phi(x) = |x - xbar(x)| - rbar(x),  xbar = sum_i w_i x_i,  rbar = sum_i w_i r_i,
///   w_i = k(|x - x_i| / R) / sum_j k(|x - x_j| / R),  k(s) = max(0, 1 - s^2)^3,
/// sampled on grid nodes and triangulated by marching tetrahedra.
///
/// Narrow band: phi is evaluated only in blocks of nodes that some particle's kernel radius R reaches;
/// a node with no particle within R is 'outside' (phi = +R) without being evaluated.
///
/// Marching tetrahedra instead of marching cubes: every grid cube is cut into the 6 tetrahedra of the
/// Kuhn (Freudenthal) triangulation, which all cubes share consistently (each square face is split along
/// the same diagonal from both sides). A tetrahedron has no ambiguous case, so the mesh is closed and
/// manifold by construction: every edge is shared by exactly two triangles, wound consistently.
/// Vertices live on grid edges (axis, face-diagonal or body-diagonal) and are shared between all triangles
/// that use that edge, so the mesh is indexed. Inside means phi < 0.

#include <cstddef>
#include <cstdint>
#include <span>

#include "paintsph/render/mesh.hpp"
#include "paintsph/splat/grid.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace render {

/// How to reconstruct the surface.
struct surface_settings {
  real cell_size = 0;                            ///< grid node spacing, m (finite, > 0; about half the particle spacing)
  real particle_radius = 0;                      ///< Zhu–Bridson r_i for every particle, m (finite, > 0). On a lattice of
                                                 ///< spacing s with kernel_radius 2 s, r = 0.5 s puts a sphere's surface at
                                                 ///< its volume-equivalent radius (see docs/architecture.md, Output).
  real kernel_radius = 0;                        ///< R, support of the weight kernel, m (finite, > particle_radius; ~2 s)
  std::size_t max_nodes = std::size_t{1} << 28;  ///< refuse grids larger than this many nodes (>= 8)

  /// Throws config_error naming the field, value and valid range.
  void validate() const;
};

/// The particles to mesh. Spans are read during the call only.
struct surface_source {
  std::span<const vec3> positions;     ///< m; non-finite positions are left out
  std::span<const std::uint8_t> skip;  ///< optional (empty = none): non-zero leaves the particle out (absorbed, ...)
  std::span<const real> radii;         ///< optional (empty = settings.particle_radius for all): r_i per particle, m
};

/// phi on a grid covering the particles (bounding box grown by kernel_radius + 2 cells), one value per
/// node, m. Nodes outside the narrow band hold +kernel_radius. Throws config_error on bad settings,
/// mismatched span sizes, no usable particle, or a grid over max_nodes.
[[nodiscard]] splat::grid3 zhu_bridson_field(const surface_source& particles, const surface_settings& settings);

/// Triangulates the iso-surface phi = iso of a one-component grid by marching tetrahedra; vertex normals
/// are unit face-area-weighted averages. Closed wherever the surface stays inside the grid (it always does
/// for zhu_bridson_field). Deterministic for any thread count.
[[nodiscard]] triangle_mesh marching_tetrahedra(const splat::grid3& phi, real iso = 0);

/// zhu_bridson_field followed by marching_tetrahedra.
[[nodiscard]] triangle_mesh extract_surface(const surface_source& particles, const surface_settings& settings);

}  // namespace render

PAINTSPH_NAMESPACE_END
