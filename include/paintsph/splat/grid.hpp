#pragma once
/// @file
/// Dense node grids that the splatter fills and renderers read without copying: grid3 (a 3D box of
/// nodes) and map2 (a 2D sheet of nodes over a plane, e.g. the paper pigment map).
///
/// Both are node-centred: node (i, j, k) sits at origin + spacing * (i, j, k). Every node holds
/// components() values next to each other (node-major), so the K pigment concentrations of one node are
/// contiguous, as they are for one particle in particle_set.

#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "paintsph/core/vec.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace splat {

/// Largest number of values (nodes * components) a grid3 or map2 may hold.
inline constexpr std::size_t max_grid_values = std::size_t{1} << 31;

/// Where a 3D node grid lies and how fine it is.
struct grid_spec {
  vec3 origin = vec3::Zero();  ///< position of node (0, 0, 0), m (finite)
  real spacing = 0;            ///< distance between neighbouring nodes, m (finite, > 0)
  ivec3 dims = ivec3::Zero();  ///< nodes per axis (each >= 1; product * components <= max_grid_values)

  /// Throws config_error naming the field ("grid_spec.dims", "grid_spec.spacing", ...), value and range.
  void validate(std::size_t components = 1) const;
  /// The grid of the given spacing whose nodes cover `box` (first node at box.lo, last node at or past box.hi).
  [[nodiscard]] static grid_spec covering(const aabb& box, real spacing);
  /// Total number of nodes.
  [[nodiscard]] std::size_t node_count() const noexcept {
    return static_cast<std::size_t>(dims.x()) * static_cast<std::size_t>(dims.y()) * static_cast<std::size_t>(dims.z());
  }
};

/// A dense 3D grid of nodes, `components` values per node, x fastest then y then z.
class grid3 {
 public:
  grid3() = default;
  /// A zero-filled grid; validates the spec (config_error on bad input).
  grid3(const grid_spec& spec, std::size_t components);

  /// The grid's placement and resolution.
  [[nodiscard]] const grid_spec& spec() const noexcept { return spec_; }
  /// Nodes per axis.
  [[nodiscard]] const ivec3& dims() const noexcept { return spec_.dims; }
  /// Node spacing, m.
  [[nodiscard]] real spacing() const noexcept { return spec_.spacing; }
  /// Position of node (0, 0, 0), m.
  [[nodiscard]] const vec3& origin() const noexcept { return spec_.origin; }
  /// Values per node.
  [[nodiscard]] std::size_t components() const noexcept { return components_; }
  /// Total number of nodes.
  [[nodiscard]] std::size_t node_count() const noexcept { return spec_.node_count(); }
  /// Linear index of node (i, j, k) (no bounds check); value c of that node is values()[index*components()+c].
  [[nodiscard]] std::size_t index(int i, int j, int k) const noexcept {
    return (static_cast<std::size_t>(k) * static_cast<std::size_t>(spec_.dims.y()) + static_cast<std::size_t>(j)) *
               static_cast<std::size_t>(spec_.dims.x()) +
           static_cast<std::size_t>(i);
  }
  /// Value c of node (i, j, k) (no bounds check).
  [[nodiscard]] real& at(int i, int j, int k, std::size_t c = 0) noexcept { return data_[index(i, j, k) * components_ + c]; }
  [[nodiscard]] real at(int i, int j, int k, std::size_t c = 0) const noexcept {  ///< read-only
    return data_[index(i, j, k) * components_ + c];
  }
  /// Position of node (i, j, k), m.
  [[nodiscard]] vec3 node_position(int i, int j, int k) const noexcept {
    return spec_.origin + spec_.spacing * vec3(static_cast<real>(i), static_cast<real>(j), static_cast<real>(k));
  }
  /// Every value, node-major, zero copy. Valid until the grid is reassigned.
  [[nodiscard]] std::span<real> values() noexcept { return data_; }
  [[nodiscard]] std::span<const real> values() const noexcept { return data_; }  ///< read-only view

 private:
  grid_spec spec_;
  std::size_t components_ = 0;
  std::vector<real> data_;
};

/// Where a 2D node sheet lies: a plane through `origin` spanned by two orthonormal axes.
struct plane_spec {
  vec3 origin = vec3::Zero();     ///< position of node (0, 0), m (finite)
  vec3 u_axis = vec3::UnitX();    ///< direction of increasing column index (unit length)
  vec3 v_axis = vec3::UnitZ();    ///< direction of increasing row index (unit, orthogonal to u_axis)
  real spacing = 0;               ///< distance between neighbouring nodes, m (finite, > 0)
  std::array<int, 2> dims{0, 0};  ///< nodes along u and along v (each >= 1)

  /// Throws config_error naming the field ("plane_spec.u_axis", ...), value and range.
  void validate(std::size_t components = 1) const;
  /// Unit normal u x v; the signed distance of x from the plane is (x - origin) . normal(), m.
  [[nodiscard]] vec3 normal() const noexcept { return u_axis.cross(v_axis); }
  /// Total number of nodes.
  [[nodiscard]] std::size_t node_count() const noexcept { return static_cast<std::size_t>(dims[0]) * static_cast<std::size_t>(dims[1]); }
};

/// A dense 2D map of nodes over a plane, `components` values per node, u fastest (rows along v).
/// Row iv, column iu matches image pixel (iu, iv) when the map is rendered.
class map2 {
 public:
  map2() = default;
  /// A zero-filled map; validates the spec (config_error on bad input).
  map2(const plane_spec& spec, std::size_t components);

  /// The map's plane and resolution.
  [[nodiscard]] const plane_spec& spec() const noexcept { return spec_; }
  /// Nodes along u.
  [[nodiscard]] int width() const noexcept { return spec_.dims[0]; }
  /// Nodes along v.
  [[nodiscard]] int height() const noexcept { return spec_.dims[1]; }
  /// Node spacing, m.
  [[nodiscard]] real spacing() const noexcept { return spec_.spacing; }
  /// Position of node (0, 0), m.
  [[nodiscard]] const vec3& origin() const noexcept { return spec_.origin; }
  /// Values per node.
  [[nodiscard]] std::size_t components() const noexcept { return components_; }
  /// Total number of nodes.
  [[nodiscard]] std::size_t node_count() const noexcept { return spec_.node_count(); }
  /// Linear index of node (iu, iv).
  [[nodiscard]] std::size_t index(int iu, int iv) const noexcept {
    return static_cast<std::size_t>(iv) * static_cast<std::size_t>(spec_.dims[0]) + static_cast<std::size_t>(iu);
  }
  /// Value c of node (iu, iv) (no bounds check).
  [[nodiscard]] real& at(int iu, int iv, std::size_t c = 0) noexcept { return data_[index(iu, iv) * components_ + c]; }
  [[nodiscard]] real at(int iu, int iv, std::size_t c = 0) const noexcept { return data_[index(iu, iv) * components_ + c]; }  ///< read-only
  /// Position of node (iu, iv), m.
  [[nodiscard]] vec3 node_position(int iu, int iv) const noexcept {
    return spec_.origin + spec_.spacing * (static_cast<real>(iu) * spec_.u_axis + static_cast<real>(iv) * spec_.v_axis);
  }
  /// Every value, node-major, zero copy. Valid until the map is reassigned.
  [[nodiscard]] std::span<real> values() noexcept { return data_; }
  [[nodiscard]] std::span<const real> values() const noexcept { return data_; }  ///< read-only view

 private:
  plane_spec spec_;
  std::size_t components_ = 0;
  std::vector<real> data_;
};

}  // namespace splat

PAINTSPH_NAMESPACE_END
