#pragma once
/// @file
/// An indexed triangle mesh (shared vertices) as produced by surface extraction and read/written by io.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "paintsph/core/vec.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace render {

/// Indexed triangle mesh. Triangles wind counter-clockwise seen from outside (right-hand normal points out).
struct triangle_mesh {
  std::vector<vec3> positions;                          ///< vertex positions, m
  std::vector<vec3> normals;                            ///< unit outward vertex normals (same size as positions, or empty)
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< vertex indices

  /// Number of vertices.
  [[nodiscard]] std::size_t vertex_count() const noexcept { return positions.size(); }
  /// Number of triangles.
  [[nodiscard]] std::size_t triangle_count() const noexcept { return triangles.size(); }
  /// True when there are no triangles.
  [[nodiscard]] bool empty() const noexcept { return triangles.empty(); }
};

/// What the edges of a mesh look like.
struct edge_report {
  std::size_t edges = 0;         ///< distinct undirected edges
  std::size_t boundary = 0;      ///< edges used by one triangle only (holes)
  std::size_t non_manifold = 0;  ///< edges used by three or more triangles
  std::size_t misoriented = 0;   ///< two-triangle edges traversed the same way by both (inconsistent winding)
  std::size_t bad_indices = 0;   ///< triangles with an out-of-range or repeated vertex index
  /// True when every edge is shared by exactly two consistently wound triangles.
  [[nodiscard]] bool watertight() const noexcept { return boundary == 0 && non_manifold == 0 && misoriented == 0 && bad_indices == 0; }
};

/// Counts boundary, non-manifold and inconsistently wound edges. O(T log T).
[[nodiscard]] edge_report check_edges(const triangle_mesh& mesh);

/// Recomputes unit vertex normals as the area-weighted average of the adjacent face normals.
void compute_face_average_normals(triangle_mesh& mesh);

/// Signed volume enclosed by a closed, outward-wound mesh, m^3 (divergence theorem).
[[nodiscard]] double enclosed_volume(const triangle_mesh& mesh) noexcept;

}  // namespace render

PAINTSPH_NAMESPACE_END
