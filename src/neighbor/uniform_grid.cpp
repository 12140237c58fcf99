#include "paintsph/neighbor/uniform_grid.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <utility>

#include "paintsph/core/parallel.hpp"

#include "counting_sort.hpp"
#include "paintsph/core/error.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace neighbor {

namespace {
// Fixed block size: the partition of the work, and so every result, is independent of the thread count.
constexpr std::size_t block = 4096;

std::size_t axis_cells(real extent, real cell) {
  const double n = std::ceil(static_cast<double>(extent) / static_cast<double>(cell));
  return n < 1.0 ? 1 : static_cast<std::size_t>(n);
}

std::size_t blocks_of(std::size_t n) { return (n + block - 1) / block; }

// Cells on a periodic axis: floor(extent / radius), with a relative slack of 1e-5 so that an extent of exactly
// n radii in float (0.012f over 3 x 0.004f) gets n cells, not n - 1. A cell may then be up to 1e-5 shorter than
// the radius; a pair that spans two cells is then at least 0.99999 radii apart, where every kernel is below
// 1e-14 of its peak.
double periodic_cells(real extent, real radius) {
  return std::floor(static_cast<double>(extent) / static_cast<double>(radius) * (1.0 + 1e-5));
}
}  // namespace

std::size_t uniform_grid::cells_needed(const aabb& domain, real cell_size) noexcept {
  if (!(cell_size > real(0)) || !domain.valid() || !all_finite(domain.lo) || !all_finite(domain.hi)) return 0;
  const vec3 e = domain.size();
  double total = 1.0;
  for (int a = 0; a < 3; ++a) total *= static_cast<double>(axis_cells(e[a], cell_size));
  return total > static_cast<double>(max_cells) * 4.0 ? max_cells * 4 : static_cast<std::size_t>(total);
}

index_stats uniform_grid::index(std::span<const vec3> points, real cell_size, const aabb& domain) {
  return index(points, cell_size, domain, periodic_axes{});
}

index_stats uniform_grid::index(std::span<const vec3> points, real cell_size, const aabb& domain, const periodic_axes& periodic) {
  if (!(std::isfinite(cell_size) && cell_size > real(0)))
    throw config_error("uniform_grid.cell_size", fmt::format("{}", cell_size), "a finite value > 0 m");
  if (!all_finite(domain.lo) || !all_finite(domain.hi) || !domain.valid())
    throw config_error("uniform_grid.domain", "a box with hi < lo or non-finite corners", "finite corners with hi >= lo");
  const std::size_t cells = cells_needed(domain, cell_size);
  if (cells > max_cells)
    throw config_error("uniform_grid.domain", fmt::format("{} cells", cells),
                       fmt::format("at most {} cells (shrink the domain or grow the cell size)", max_cells));
  if (points.size() >= std::size_t{0xffffffffu})
    throw config_error("uniform_grid.points", fmt::format("{}", points.size()), "fewer than 2^32 - 1 points");

  const vec3 e = domain.size();
  for (int a = 0; a < 3; ++a) {
    if (!periodic[static_cast<std::size_t>(a)]) continue;
    // A periodic axis needs 3 distinct cells of at least the radius, so that the 27 neighbouring cells of every
    // cell are distinct and a pair across the face is found once.
    if (!(periodic_cells(e[a], cell_size) >= 3.0))
      throw config_error("uniform_grid.periodic", fmt::format("axis {} of extent {} m", "xyz"[a], e[a]),
                         fmt::format("an extent of at least 3 search radii ({} m) on a periodic axis", 3 * cell_size));
  }

  domain_ = domain;
  cell_ = cell_size;
  periodic_ = periodic_box::make(domain, periodic);
  for (int a = 0; a < 3; ++a) {
    if (periodic[static_cast<std::size_t>(a)]) {
      const double cells_on_axis = periodic_cells(e[a], cell_size);
      dims_[a] = static_cast<int>(cells_on_axis);
      inv_cell_[a] = static_cast<real>(cells_on_axis / static_cast<double>(e[a]));
    } else {
      dims_[a] = static_cast<int>(axis_cells(e[a], cell_size));
      inv_cell_[a] = real(1) / cell_size;
    }
  }

  const std::size_t n = points.size();
  const auto invalid_cell = static_cast<std::uint32_t>(cells);  // non-finite points: one extra bucket no query visits
  const auto dx = static_cast<std::uint32_t>(dims_.x()), dxy = dx * static_cast<std::uint32_t>(dims_.y());
  keys_.resize(n);
  block_stats_.resize(blocks_of(n));

  // Cell of each point (each block writes its own slots; integer counts sum the same in any order).
  parallel_for_ranges(blocks_of(n), 1, [&](std::size_t br_begin, std::size_t br_end) {
    for (std::size_t b = br_begin; b != br_end; ++b) {
      std::size_t outside = 0, bad = 0;
      const std::size_t end = std::min(n, (b + 1) * block);
      for (std::size_t i = b * block; i < end; ++i) {
        if (!all_finite(points[i])) {
          keys_[i] = invalid_cell;
          ++bad;
          continue;
        }
        const vec3 p = periodic_.any ? periodic_.wrap(points[i]) : points[i];
        const ivec3 c = cell_of(p);
        keys_[i] = static_cast<std::uint32_t>(c.z()) * dxy + static_cast<std::uint32_t>(c.y()) * dx + static_cast<std::uint32_t>(c.x());
        outside += domain.contains(p) ? 0 : 1;
      }
      block_stats_[b] = {outside, bad};
    }
  });
  index_stats stats;
  for (const index_stats& b : block_stats_) {
    stats.outside += b.outside;
    stats.non_finite += b.non_finite;
  }

  // Counting sort by cell (stable: points keep their input order inside a cell).
  detail::counting_sort(keys_, cells + 1, cell_start_, sorted_, hist_, sort_sums_);
  // The fullest cell bounds the candidates a list build gathers (27 cells), so it can size them up front.
  max_cell_points_ = parallel_reduce_each(
      cells, std::uint32_t{0}, [&](std::size_t c) { return cell_start_[c + 1] - cell_start_[c]; },
      [](std::uint32_t a, std::uint32_t b) { return std::max(a, b); });

  sx_.resize(n);
  sy_.resize(n);
  sz_.resize(n);
  parallel_for_ranges(n, block, [&](std::size_t r_begin, std::size_t r_end) {
    for (std::size_t k = r_begin; k != r_end; ++k) {
      const vec3 p = periodic_.any ? periodic_.wrap(points[sorted_[k]]) : points[sorted_[k]];
      sx_[k] = p.x();
      sy_[k] = p.y();
      sz_[k] = p.z();
    }
  });
  return stats;
}

std::vector<std::uint32_t> uniform_grid::morton_order() const {
  const std::size_t cells = cell_count(), n = sorted_.size();
  std::vector<std::uint32_t> out(n);
  if (n == 0) return out;
  // Bits per axis; the product of the dimensions is at most max_cells, so all bits fit in 64.
  int bits[3];
  for (int a = 0; a < 3; ++a) bits[a] = static_cast<int>(std::bit_width(static_cast<unsigned>(dims_[a] - 1)));
  const int levels = std::max({bits[0], bits[1], bits[2]});
  auto code = [&](std::size_t c) {
    const std::size_t dx = static_cast<std::size_t>(dims_.x()), dy = static_cast<std::size_t>(dims_.y());
    const std::uint64_t v[3] = {c % dx, (c / dx) % dy, c / (dx * dy)};
    std::uint64_t m = 0;
    int pos = 0;
    for (int l = 0; l < levels; ++l)
      for (int a = 0; a < 3; ++a)
        if (l < bits[a]) m |= ((v[a] >> l) & 1u) << pos++;
    return m;
  };
  // (Morton code, cell) of every non-empty cell; the codes are distinct, so any sort gives one answer.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> filled;
  for (std::size_t c = 0; c < cells; ++c)
    if (cell_start_[c + 1] > cell_start_[c]) filled.emplace_back(code(c), static_cast<std::uint32_t>(c));
  std::sort(filled.begin(), filled.end());
  std::vector<std::uint32_t> at(filled.size() + 1, 0);
  for (std::size_t f = 0; f < filled.size(); ++f) {
    const std::uint32_t c = filled[f].second;
    at[f + 1] = at[f] + (cell_start_[c + 1] - cell_start_[c]);
  }
  parallel_for_ranges(filled.size(), 256, [&](std::size_t r_begin, std::size_t r_end) {
    for (std::size_t f = r_begin; f != r_end; ++f) {
      const std::uint32_t c = filled[f].second;
      std::copy(sorted_.begin() + cell_start_[c], sorted_.begin() + cell_start_[c + 1], out.begin() + at[f]);
    }
  });
  // The non-finite points last, as in cell_order().
  std::copy(sorted_.begin() + cell_start_[cells], sorted_.end(), out.begin() + at.back());
  return out;
}

void uniform_grid::renumber(std::span<const std::uint32_t> order) {
  const std::size_t n = sorted_.size();
  PAINTSPH_ASSERT(order.size() == n);
  std::vector<std::uint32_t> inverse(n);
  parallel_for_ranges(n, block, [&](std::size_t r_begin, std::size_t r_end) {
    for (std::size_t k = r_begin; k != r_end; ++k) inverse[order[k]] = static_cast<std::uint32_t>(k);
  });
  // `order` may be cell_order() itself: it is not read after this point.
  parallel_for_ranges(n, block, [&](std::size_t r_begin, std::size_t r_end) {
    for (std::size_t k = r_begin; k != r_end; ++k) sorted_[k] = inverse[sorted_[k]];
  });
}

}  // namespace neighbor

PAINTSPH_NAMESPACE_END
