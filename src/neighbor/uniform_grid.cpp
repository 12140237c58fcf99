#include "paintsph/neighbor/uniform_grid.hpp"

#include <algorithm>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "paintsph/core/error.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace neighbor {

namespace {
// Fixed block size: the partition of the work, and so every result, is independent of the thread count.
constexpr std::size_t block = 512;

std::size_t axis_cells(real extent, real cell) {
  const double n = std::ceil(static_cast<double>(extent) / static_cast<double>(cell));
  return n < 1.0 ? 1 : static_cast<std::size_t>(n);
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
  if (!(std::isfinite(cell_size) && cell_size > real(0)))
    throw config_error("uniform_grid.cell_size", fmt::format("{}", cell_size), "a finite value > 0 m");
  if (!all_finite(domain.lo) || !all_finite(domain.hi) || !domain.valid())
    throw config_error("uniform_grid.domain", "a box with hi < lo or non-finite corners", "finite corners with hi >= lo");
  const std::size_t cells = cells_needed(domain, cell_size);
  if (cells > max_cells)
    throw config_error("uniform_grid.domain", fmt::format("{} cells", cells), fmt::format("at most {} cells (shrink the domain or grow the cell size)", max_cells));
  if (points.size() >= std::size_t{0xffffffffu})
    throw config_error("uniform_grid.points", fmt::format("{}", points.size()), "fewer than 2^32 - 1 points");

  domain_ = domain;
  cell_ = cell_size;
  inv_cell_ = real(1) / cell_size;
  const vec3 e = domain.size();
  for (int a = 0; a < 3; ++a) dims_[a] = static_cast<int>(axis_cells(e[a], cell_size));

  const std::size_t n = points.size();
  const std::size_t invalid_cell = cells;  // non-finite points go into one extra bucket no query visits
  std::vector<std::uint32_t> cell_of_point(n);
  index_stats stats;

  // Cell of each point (parallel, each writes its own slot).
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, block), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const vec3& p = points[i];
      if (!all_finite(p)) {
        cell_of_point[i] = static_cast<std::uint32_t>(invalid_cell);
        continue;
      }
      const ivec3 c = cell_of(p);
      cell_of_point[i] = static_cast<std::uint32_t>((static_cast<std::size_t>(c.z()) * static_cast<std::size_t>(dims_.y()) + static_cast<std::size_t>(c.y())) *
                                                        static_cast<std::size_t>(dims_.x()) +
                                                    static_cast<std::size_t>(c.x()));
    }
  }, tbb::simple_partitioner{});

  // Counting sort by cell (stable: points keep their input order inside a cell).
  cell_start_.assign(cells + 2, 0);
  for (std::size_t i = 0; i < n; ++i) {
    ++cell_start_[cell_of_point[i] + 1];
    if (cell_of_point[i] == invalid_cell) {
      ++stats.non_finite;
    } else if (!domain.contains(points[i])) {
      ++stats.outside;
    }
  }
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  sorted_.resize(n);
  {
    std::vector<std::uint32_t> cursor(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) sorted_[cursor[cell_of_point[i]]++] = static_cast<std::uint32_t>(i);
  }

  sx_.resize(n);
  sy_.resize(n);
  sz_.resize(n);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, block), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t k = r.begin(); k != r.end(); ++k) {
      const vec3& p = points[sorted_[k]];
      sx_[k] = p.x();
      sy_[k] = p.y();
      sz_[k] = p.z();
    }
  }, tbb::simple_partitioner{});
  return stats;
}

void uniform_grid::fill_lists(std::span<const vec3> queries, bool exclude_self, neighbor_lists& out) const {
  const std::size_t n = queries.size();
  const std::size_t blocks = (n + block - 1) / block;
  std::vector<std::vector<std::uint32_t>> found(blocks);
  out.offsets.assign(n + 1, 0);
  const real r2 = cell_ * cell_;

  // One pass: each block of queries appends its neighbours to its own buffer and records its counts.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1), [&](const tbb::blocked_range<std::size_t>& br) {
    for (std::size_t b = br.begin(); b != br.end(); ++b) {
      auto& buf = found[b];
      buf.reserve(block * 40);
      const std::size_t end = std::min(n, (b + 1) * block);
      for (std::size_t i = b * block; i < end; ++i) {
        const vec3& p = queries[i];
        const std::size_t before = buf.size();
        if (all_finite(p) && !sorted_.empty()) {
          const real px = p.x(), py = p.y(), pz = p.z();
          visit_rows(cell_of(p), [&](std::uint32_t kb, std::uint32_t ke) {
            for (std::uint32_t k = kb; k < ke; ++k) {
              const real dx = sx_[k] - px, dy = sy_[k] - py, dz = sz_[k] - pz;
              if (dx * dx + dy * dy + dz * dz < r2 && !(exclude_self && sorted_[k] == i)) buf.push_back(sorted_[k]);
            }
          });
        }
        out.offsets[i + 1] = static_cast<std::uint32_t>(buf.size() - before);
      }
    }
  }, tbb::simple_partitioner{});

  for (std::size_t i = 0; i < n; ++i) out.offsets[i + 1] += out.offsets[i];
  out.indices.resize(out.offsets[n]);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1), [&](const tbb::blocked_range<std::size_t>& br) {
    for (std::size_t b = br.begin(); b != br.end(); ++b) {
      std::copy(found[b].begin(), found[b].end(), out.indices.begin() + out.offsets[b * block]);
    }
  }, tbb::simple_partitioner{});
}

void uniform_grid::build_self_lists(neighbor_lists& out) const {
  // The queries are the indexed points themselves, in their original order.
  std::vector<vec3> pts(sorted_.size());
  for (std::size_t k = 0; k < sorted_.size(); ++k) pts[sorted_[k]] = vec3(sx_[k], sy_[k], sz_[k]);
  // Points that went into the non-finite bucket stay non-finite in pts (their copy is the input value).
  fill_lists(pts, true, out);
}

void uniform_grid::build_query_lists(std::span<const vec3> queries, neighbor_lists& out) const { fill_lists(queries, false, out); }

}  // namespace neighbor

PAINTSPH_NAMESPACE_END
