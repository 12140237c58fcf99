#pragma once
// Internal: particles binned into blocks of grid nodes, for gather-form splatting (splatter, surface).
//
// The node grid (dims nodes per axis, node n at n * dx in local coordinates) is cut into cubic blocks of
// `block` nodes. Particles are counting-sorted (stably, serially, so the order is fixed) into the block
// cell holding them, clamped into the border cells. A block then visits every particle whose support
// can reach it by scanning the (2R+1)^3 surrounding cells, R = ceil(radius / (block * dx)): the
// particle at true cell t touches only blocks in [t - R, t + R], and clamping keeps a border particle
// inside that range of every block it touches.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "paintsph/core/parallel.hpp"

#include "paintsph/core/vec.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace splat::detail {

/// floor and ceil to int for |x| well inside int range (std::ceil is a libm call without SSE4.1).
inline int floor_int(real x) noexcept {
  const int t = static_cast<int>(x);
  return t - (static_cast<real>(t) > x ? 1 : 0);
}
inline int ceil_int(real x) noexcept {
  const int t = static_cast<int>(x);
  return t + (static_cast<real>(t) < x ? 1 : 0);
}

class block_bins {
 public:
  /// local: particle positions relative to node 0, m; non-finite entries are left out. Particles whose
  /// support box misses the node box entirely are left out too.
  void build(std::span<const vec3> local, const ivec3& dims, real dx, real radius, int block) {
    dims_ = dims;
    block_ = block;
    dx_ = dx;
    radius_ = radius;
    for (int a = 0; a < 3; ++a) nb_[a] = (dims[a] + block - 1) / block;
    const double reach = static_cast<double>(radius) / (static_cast<double>(block) * static_cast<double>(dx));
    reach_ = static_cast<int>(std::ceil(reach));
    const std::size_t cells = static_cast<std::size_t>(nb_.x()) * static_cast<std::size_t>(nb_.y()) * static_cast<std::size_t>(nb_.z());
    const std::size_t n = local.size();
    const auto none = static_cast<std::uint32_t>(cells);
    std::vector<std::uint32_t> cell(n);
    const real cell_size = static_cast<real>(block) * dx;
    parallel_for_ranges(n, 4096, [&](std::size_t r_begin, std::size_t r_end) {
      for (std::size_t i = r_begin; i != r_end; ++i) {
        const vec3& q = local[i];
        bool use = all_finite(q);
        for (int a = 0; a < 3 && use; ++a) {
          const real hi = static_cast<real>(dims[a] - 1) * dx;
          if (q[a] < -radius || q[a] > hi + radius) use = false;
        }
        if (!use) {
          cell[i] = none;
          continue;
        }
        std::size_t c[3];
        for (int a = 0; a < 3; ++a) {
          const real t = q[a] / cell_size;
          c[a] = t <= real(0) ? 0 : std::min(static_cast<std::size_t>(t), static_cast<std::size_t>(nb_[a] - 1));
        }
        cell[i] = static_cast<std::uint32_t>((c[2] * static_cast<std::size_t>(nb_.y()) + c[1]) * static_cast<std::size_t>(nb_.x()) + c[0]);
      }
    });
    start_.assign(cells + 2, 0);
    for (std::size_t i = 0; i < n; ++i) ++start_[cell[i] + 1];
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    order_.resize(start_[cells]);
    std::vector<std::uint32_t> cursor(start_.begin(), start_.end() - 2);
    for (std::size_t i = 0; i < n; ++i)
      if (cell[i] != none) order_[cursor[cell[i]]++] = static_cast<std::uint32_t>(i);
    pos_.resize(order_.size());
    for (std::size_t k = 0; k < order_.size(); ++k) pos_[k] = local[order_[k]];
  }

  /// Blocks per axis.
  [[nodiscard]] const ivec3& blocks() const noexcept { return nb_; }
  [[nodiscard]] std::size_t block_count() const noexcept {
    return static_cast<std::size_t>(nb_.x()) * static_cast<std::size_t>(nb_.y()) * static_cast<std::size_t>(nb_.z());
  }
  [[nodiscard]] ivec3 block_coords(std::size_t b) const noexcept {
    const auto nx = static_cast<std::size_t>(nb_.x()), ny = static_cast<std::size_t>(nb_.y());
    return {static_cast<int>(b % nx), static_cast<int>((b / nx) % ny), static_cast<int>(b / (nx * ny))};
  }
  /// First node and one-past-last node of block b per axis.
  [[nodiscard]] ivec3 block_lo(const ivec3& b) const noexcept { return b * block_; }
  [[nodiscard]] ivec3 block_hi(const ivec3& b) const noexcept { return (b.array() * block_ + block_).min(dims_.array()); }

  /// Calls f(sorted_index, local_position, node_lo, node_hi) for every particle whose support box meets
  /// block b, with the inclusive node range it covers inside the block. Fixed order.
  template <class F>
  void for_each_candidate(const ivec3& b, F&& f) const {
    const ivec3 lo = block_lo(b), hi = block_hi(b);
    const int z0 = std::max(0, b.z() - reach_), z1 = std::min(nb_.z() - 1, b.z() + reach_);
    const int y0 = std::max(0, b.y() - reach_), y1 = std::min(nb_.y() - 1, b.y() + reach_);
    const int x0 = std::max(0, b.x() - reach_), x1 = std::min(nb_.x() - 1, b.x() + reach_);
    const real inv = real(1) / dx_;
    for (int z = z0; z <= z1; ++z)
      for (int y = y0; y <= y1; ++y) {
        const std::size_t row = (static_cast<std::size_t>(z) * static_cast<std::size_t>(nb_.y()) + static_cast<std::size_t>(y)) *
                                static_cast<std::size_t>(nb_.x());
        const std::uint32_t kb = start_[row + static_cast<std::size_t>(x0)], ke = start_[row + static_cast<std::size_t>(x1) + 1];
        for (std::uint32_t k = kb; k < ke; ++k) {
          const vec3& q = pos_[k];
          ivec3 nlo, nhi;
          bool empty = false;
          for (int a = 0; a < 3; ++a) {
            // q is within radius of the node box, so these stay small and convert safely.
            nlo[a] = std::max(lo[a], ceil_int((q[a] - radius_) * inv));
            nhi[a] = std::min(hi[a] - 1, floor_int((q[a] + radius_) * inv));
            empty = empty || nlo[a] > nhi[a];
          }
          if (!empty) f(order_[k], q, nlo, nhi);
        }
      }
  }

  /// True when no particle at all can reach block b (lets callers skip it cheaply).
  [[nodiscard]] bool block_empty(const ivec3& b) const noexcept {
    const int z0 = std::max(0, b.z() - reach_), z1 = std::min(nb_.z() - 1, b.z() + reach_);
    const int y0 = std::max(0, b.y() - reach_), y1 = std::min(nb_.y() - 1, b.y() + reach_);
    const int x0 = std::max(0, b.x() - reach_), x1 = std::min(nb_.x() - 1, b.x() + reach_);
    for (int z = z0; z <= z1; ++z)
      for (int y = y0; y <= y1; ++y) {
        const std::size_t row = (static_cast<std::size_t>(z) * static_cast<std::size_t>(nb_.y()) + static_cast<std::size_t>(y)) *
                                static_cast<std::size_t>(nb_.x());
        if (start_[row + static_cast<std::size_t>(x0)] != start_[row + static_cast<std::size_t>(x1) + 1]) return false;
      }
    return true;
  }

  /// Number of particles kept.
  [[nodiscard]] std::size_t size() const noexcept { return order_.size(); }

 private:
  ivec3 dims_ = ivec3::Zero(), nb_ = ivec3::Zero();
  int block_ = 8, reach_ = 1;
  real dx_ = 0, radius_ = 0;
  std::vector<std::uint32_t> start_, order_;
  std::vector<vec3> pos_;
};

/// Runs body(block_coords) for every block in parallel over a fixed partition (one block per task).
template <class F>
void for_each_block(const block_bins& bins, F&& body) {
  parallel_for_ranges(bins.block_count(), 1, [&](std::size_t r_begin, std::size_t r_end) {
    for (std::size_t b = r_begin; b != r_end; ++b) body(bins.block_coords(b));
  });
}

}  // namespace splat::detail

PAINTSPH_NAMESPACE_END
