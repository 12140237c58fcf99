#pragma once
/// @file
/// Uniform-grid neighbour search: counting sort of points into cubic cells plus cached CSR neighbour lists.
///
/// Domain: a bounded box. Points outside it are not lost: they are clamped into the border cells, which
/// keeps every neighbour pair correct (clamping never separates two cells that were adjacent) and only
/// costs speed when many points are outside; index_stats::outside counts them. Points with a NaN or
/// infinite coordinate go into no cell, have no neighbours, and are counted in index_stats::non_finite.
///
/// Periodic axes (index() with a periodic_axes argument): on a periodic axis the cells wrap around. The axis is cut
/// into floor(extent / radius) >= 3 cells of size extent / floor(extent / radius) >= radius, coordinates are
/// wrapped into [lo, hi) before they are sorted and searched, and a neighbour across the periodic face is found
/// once, at its nearest image (the distance test adds the period to the coordinates of the wrapped cells). On
/// the other axes nothing changes: without periodic axes the cells, the lists and their order are exactly those
/// of the non-periodic grid.
///
/// Results are identical for any thread count: every parallel loop writes only its own slots, over a
/// fixed partition of the work.

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "paintsph/core/vec.hpp"
#include "paintsph/neighbor/periodic.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace neighbor {

/// Compressed sparse rows: the neighbours of query i are indices[offsets[i] .. offsets[i+1]).
struct neighbor_lists {
  std::vector<std::uint32_t> offsets;  ///< size queries + 1
  std::vector<std::uint32_t> indices;  ///< indices into the indexed point set

  /// Neighbours of query i.
  [[nodiscard]] std::span<const std::uint32_t> of(std::size_t i) const noexcept {
    return {indices.data() + offsets[i], indices.data() + offsets[i + 1]};
  }
  /// Number of queries the lists were built for.
  [[nodiscard]] std::size_t queries() const noexcept { return offsets.empty() ? 0 : offsets.size() - 1; }
  /// Total number of (query, neighbour) pairs.
  [[nodiscard]] std::size_t pairs() const noexcept { return indices.size(); }
};

/// What index() found about its input.
struct index_stats {
  std::size_t outside = 0;     ///< finite points outside the domain (clamped into border cells)
  std::size_t non_finite = 0;  ///< points with a NaN or infinite coordinate (left out of every cell)
};

namespace detail {
/// Scratch of one chunk of the neighbour-list build (uniform_grid_lists.cpp): the candidates gathered from the
/// 27 cells around a run of queries (SoA, with SIMD slack) and the ids the chunk found. Kept by the grid between
/// calls so that a build of lists no larger than the last one allocates nothing.
struct list_chunk_scratch {
  std::vector<real> x, y, z;       ///< candidate coordinates, m
  std::vector<std::uint32_t> id;   ///< candidate indices
  std::size_t size = 0;            ///< candidates in use
  std::vector<std::uint32_t> out;  ///< the chunk's neighbour ids, in sorted-query order (only a prefix is used)
};
}  // namespace detail

/// Largest number of cells a grid may have (the domain divided by the cell size).
inline constexpr std::size_t max_cells = std::size_t{1} << 26;

/// Uniform grid over a bounded domain; cell size = search radius (on periodic axes: the smallest cell size >= the
/// radius that divides the extent).
class uniform_grid {
 public:
  /// Number of cells the grid would need for this domain and cell size (to validate settings up front).
  [[nodiscard]] static std::size_t cells_needed(const aabb& domain, real cell_size) noexcept;

  /// Sorts the points into cells (counting sort). The points are copied in cell order, so the span
  /// need not outlive the call. Throws config_error if the domain is invalid, cell_size <= 0, or the
  /// grid would need more than max_cells cells.
  index_stats index(std::span<const vec3> points, real cell_size, const aabb& domain);
  /// As index(points, cell_size, domain), with the axes marked in `periodic` periodic: cell_size is then the
  /// search radius, m, and on a periodic axis the domain extent must hold at least 3 radii (else config_error
  /// naming uniform_grid.periodic). Points outside the domain on a periodic axis are wrapped into it.
  index_stats index(std::span<const vec3> points, real cell_size, const aabb& domain, const periodic_axes& periodic);

  /// Builds the neighbour lists of the indexed points among themselves (self excluded), radius = cell size:
  /// j is in out.of(i) when |x_i - x_j| < cell size. Lists are in the original numbering (or the one set by
  /// renumber()); the order inside a list is fixed (cell order of the neighbours). Reuses out's storage and the
  /// grid's own scratch, so a build no larger than an earlier one allocates nothing; for that reason two list
  /// builds must not run at the same time on one grid (they may on different grids).
  void build_self_lists(neighbor_lists& out) const;
  /// Builds, for each query point, the list of indexed points within the cell size of it (strictly less).
  /// Non-finite queries get empty lists. Reuses out's storage and the grid's scratch (see build_self_lists).
  void build_query_lists(std::span<const vec3> queries, neighbor_lists& out) const;

  /// Calls f(j) for every indexed point j with |x_j - p| < radius (radius <= cell size), in a fixed order (on
  /// periodic axes the distance is that of the nearest image).
  template <class F>
  void for_each_near(const vec3& p, real radius, F&& f) const;

  /// The permutation that puts the points in cell order: new k = old cell_order()[k]. Cells are in
  /// x-fastest linear order; inside a cell points keep their input order; non-finite points come last.
  [[nodiscard]] std::span<const std::uint32_t> cell_order() const noexcept { return sorted_; }
  /// The permutation that puts the points in Morton (Z-curve) order of their cells: new k = old
  /// morton_order()[k]. Inside a cell points keep their input order; non-finite points come last.
  /// Better locality than cell_order() when rows of cells are long (large domains).
  [[nodiscard]] std::vector<std::uint32_t> morton_order() const;
  /// Tells the grid that the indexed points were permuted by `order` (new k = old order[k], for example
  /// particle_set::reorder(cell_order())), so that every index the grid hands out refers to the new
  /// numbering, without indexing again. `order` must be a permutation of [0, size()); it may alias
  /// cell_order().
  void renumber(std::span<const std::uint32_t> order);
  /// Start of each cell's run in cell_order(); size cell_count() + 2 (the last run holds non-finite points).
  [[nodiscard]] std::span<const std::uint32_t> cell_starts() const noexcept { return cell_start_; }
  /// Number of cells per axis.
  [[nodiscard]] const ivec3& dims() const noexcept { return dims_; }
  /// Total number of cells.
  [[nodiscard]] std::size_t cell_count() const noexcept {
    return static_cast<std::size_t>(dims_.x()) * static_cast<std::size_t>(dims_.y()) * static_cast<std::size_t>(dims_.z());
  }
  /// Search radius (the cell size on the non-periodic axes), m.
  [[nodiscard]] real cell_size() const noexcept { return cell_; }
  /// The periodic axes of the last index() call and the domain's extents on them.
  [[nodiscard]] const periodic_box& periodic() const noexcept { return periodic_; }
  /// The domain, m.
  [[nodiscard]] const aabb& domain() const noexcept { return domain_; }
  /// Number of indexed points.
  [[nodiscard]] std::size_t size() const noexcept { return sorted_.size(); }
  /// Cell coordinates of p, clamped into the grid (p must be finite).
  [[nodiscard]] ivec3 cell_of(const vec3& p) const noexcept;

 private:
  template <class F>
  void visit_rows(const ivec3& c, F&& f) const;
  // Periodic grids: f(begin, end, shift) for each contiguous run of the 27 neighbouring cells, where shift (m)
  // is what the points of the run must be moved by to be the nearest images of points of cell c.
  template <class F>
  void visit_rows_wrapped(const ivec3& c, F&& f) const;
  struct sorted_queries;
  void fill_lists(const sorted_queries& q, bool exclude_self, neighbor_lists& out) const;

  aabb domain_;
  real cell_ = 0;
  vec3 inv_cell_ = vec3::Zero();  // cells per metre on each axis
  periodic_box periodic_;
  ivec3 dims_ = ivec3::Zero();
  std::vector<std::uint32_t> cell_start_;   // size cells + 2
  std::vector<std::uint32_t> sorted_;       // original index of the k-th point in cell order
  std::vector<real> sx_, sy_, sz_;          // coordinates in cell order (SoA for vectorised distance tests)
  std::vector<std::uint32_t> keys_, hist_;  // index() scratch, kept to avoid page faults on every call
  std::uint32_t max_cell_points_ = 0;       // points in the fullest cell
  std::vector<std::uint64_t> sort_sums_;    // counting-sort scratch of index()
  std::vector<index_stats> block_stats_;    // index() scratch: what each block of points found
  // List-build scratch (build_self_lists, build_query_lists), kept so that a step allocates nothing.
  mutable std::vector<detail::list_chunk_scratch> chunks_;  // one per chunk of sorted queries
  mutable std::vector<std::uint32_t> q_keys_, q_start_, q_order_, q_hist_;
  mutable std::vector<std::uint64_t> q_sums_;
  mutable std::vector<real> qx_, qy_, qz_;
};

/// The neighbour-search policy slot: index(points, h, domain) indexes a point set and counts the points outside the
/// domain or not finite; build_self_lists(lists) then gives each indexed point the others within h (itself left
/// out), build_query_lists(queries, lists) each query point the indexed points within h. Optional: cell_order()
/// (orders_cells) and index(points, h, domain, periodic_axes) for periodic axes.
template <class N>
concept neighbor_search = std::default_initializable<N> && std::copyable<N> &&
    requires(N n, const N cn, std::span<const vec3> x, real h, const aabb& d, neighbor_lists& l) {
  { n.index(x, h, d) } -> std::same_as<index_stats>;
  cn.build_self_lists(l);
  cn.build_query_lists(x, l);
};

/// A neighbour search that can also give the indexed points in cell order (the simulation then sorts its particles
/// into that order every settings.reorder_interval sub-steps, for memory locality).
template <class N>
concept orders_cells = neighbor_search<N> && requires(const N cn) {
  { cn.cell_order() } -> std::convertible_to<std::span<const std::uint32_t>>;
};

static_assert(orders_cells<uniform_grid>);

// ---- implementation of the templates ----

inline ivec3 uniform_grid::cell_of(const vec3& p) const noexcept {
  ivec3 c;
  for (int a = 0; a < 3; ++a) {
    const real t = (p[a] - domain_.lo[a]) * inv_cell_[a];
    const real clamped = t < real(0) ? real(0) : (t >= static_cast<real>(dims_[a]) ? static_cast<real>(dims_[a] - 1) : t);
    c[a] = static_cast<int>(clamped);
  }
  return c;
}

template <class F>
void uniform_grid::visit_rows(const ivec3& c, F&& f) const {
  const int x0 = c.x() > 0 ? c.x() - 1 : 0;
  const int x1 = c.x() + 1 < dims_.x() ? c.x() + 1 : dims_.x() - 1;
  for (int z = c.z() - 1; z <= c.z() + 1; ++z) {
    if (z < 0 || z >= dims_.z()) continue;
    for (int y = c.y() - 1; y <= c.y() + 1; ++y) {
      if (y < 0 || y >= dims_.y()) continue;
      const std::size_t row = (static_cast<std::size_t>(z) * static_cast<std::size_t>(dims_.y()) + static_cast<std::size_t>(y)) *
                              static_cast<std::size_t>(dims_.x());
      f(cell_start_[row + static_cast<std::size_t>(x0)], cell_start_[row + static_cast<std::size_t>(x1) + 1]);
    }
  }
}

template <class F>
void uniform_grid::visit_rows_wrapped(const ivec3& c, F&& f) const {
  const auto row_of = [&](int y, int z) {
    return (static_cast<std::size_t>(z) * static_cast<std::size_t>(dims_.y()) + static_cast<std::size_t>(y)) *
           static_cast<std::size_t>(dims_.x());
  };
  // The x runs of a row: [x0, x1] unshifted, plus the wrapped cell on either side (dims >= 3 on a periodic axis,
  // so the three cells are distinct).
  const int x0 = c.x() > 0 ? c.x() - 1 : 0;
  const int x1 = c.x() + 1 < dims_.x() ? c.x() + 1 : dims_.x() - 1;
  const bool px = periodic_.axes[0];
  const bool wrap_lo = px && c.x() == 0, wrap_hi = px && c.x() + 1 == dims_.x();
  for (int dz = -1; dz <= 1; ++dz) {
    int z = c.z() + dz;
    real sz = 0;
    if (z < 0 || z >= dims_.z()) {
      if (!periodic_.axes[2]) continue;
      sz = z < 0 ? -periodic_.extent.z() : periodic_.extent.z();
      z = z < 0 ? z + dims_.z() : z - dims_.z();
    }
    for (int dy = -1; dy <= 1; ++dy) {
      int y = c.y() + dy;
      real sy = 0;
      if (y < 0 || y >= dims_.y()) {
        if (!periodic_.axes[1]) continue;
        sy = y < 0 ? -periodic_.extent.y() : periodic_.extent.y();
        y = y < 0 ? y + dims_.y() : y - dims_.y();
      }
      const std::size_t row = row_of(y, z);
      if (wrap_lo) {
        const std::size_t last = row + static_cast<std::size_t>(dims_.x() - 1);
        f(cell_start_[last], cell_start_[last + 1], vec3(-periodic_.extent.x(), sy, sz));
      }
      f(cell_start_[row + static_cast<std::size_t>(x0)], cell_start_[row + static_cast<std::size_t>(x1) + 1], vec3(0, sy, sz));
      if (wrap_hi) f(cell_start_[row], cell_start_[row + 1], vec3(periodic_.extent.x(), sy, sz));
    }
  }
}

template <class F>
void uniform_grid::for_each_near(const vec3& p, real radius, F&& f) const {
  if (!all_finite(p) || sorted_.empty()) return;
  const real r2 = radius * radius;
  if (periodic_.any) {
    const vec3 q = periodic_.wrap(p);
    visit_rows_wrapped(cell_of(q), [&](std::uint32_t b, std::uint32_t e, const vec3& s) {
      const vec3 o = q - s;  // the query seen from the run's unshifted coordinates
      for (std::uint32_t k = b; k < e; ++k) {
        const real dx = sx_[k] - o.x(), dy = sy_[k] - o.y(), dz = sz_[k] - o.z();
        if (dx * dx + dy * dy + dz * dz < r2) f(sorted_[k]);
      }
    });
    return;
  }
  visit_rows(cell_of(p), [&](std::uint32_t b, std::uint32_t e) {
    for (std::uint32_t k = b; k < e; ++k) {
      const real dx = sx_[k] - p.x(), dy = sy_[k] - p.y(), dz = sz_[k] - p.z();
      if (dx * dx + dy * dy + dz * dz < r2) f(sorted_[k]);
    }
  });
}

}  // namespace neighbor

PAINTSPH_NAMESPACE_END
