// The CSR neighbour-list build of uniform_grid.
//
// Queries are taken in cell order. For each run of queries that share a cell, the candidates of the 27
// neighbouring cells (9 contiguous row ranges of the sorted points) are gathered once into a small SoA
// buffer, keeping only those closer than the radius to the bounding box of the run; then every query of
// the run filters that buffer with a SIMD distance test and writes its hits in one pass. Work is cut
// into fixed chunks of sorted queries, each with its own output buffer, so results do not depend on the
// thread count.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "paintsph/core/parallel.hpp"

#include "counting_sort.hpp"
#include "paintsph/core/storage.hpp"
#include "paintsph/neighbor/uniform_grid.hpp"

#if !PAINTSPH_DOUBLE && defined(__AVX512F__)
#include <immintrin.h>
#define PAINTSPH_GRID_AVX512 1
#elif !PAINTSPH_DOUBLE && defined(__AVX2__)
#include <immintrin.h>
#define PAINTSPH_GRID_AVX2 1
#elif !PAINTSPH_DOUBLE && defined(__SSE2__)
#include <emmintrin.h>
#define PAINTSPH_GRID_SSE2 1
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__linux__)
// A default x86-64 build also compiles the AVX2 filter (target attribute) and runs it on CPUs that have AVX2.
#include <immintrin.h>
#define PAINTSPH_GRID_AVX2_VARIANT 1
#endif
#endif

PAINTSPH_NAMESPACE_BEGIN

namespace neighbor {

struct uniform_grid::sorted_queries {
  const real* x;  // coordinates in cell order
  const real* y;
  const real* z;
  const std::uint32_t* start;  // first sorted query of each cell, size cells + 2
  const std::uint32_t* id;     // query index of the k-th sorted query
  std::size_t n;               // number of queries
};

namespace {

constexpr std::size_t chunk = 1024;  // sorted queries per task (fixed partition)
constexpr std::size_t pad = 16;      // candidate buffers and outputs have this much slack (SIMD width)

using chunk_scratch = detail::list_chunk_scratch;

// Makes room for m candidates (plus the SIMD slack); grows only.
void reserve_candidates(chunk_scratch& c, std::size_t m) {
  if (c.x.size() >= m + pad) return;
  const std::size_t cap = std::max(m + pad, 2 * c.x.size());
  c.x.resize(cap);
  c.y.resize(cap);
  c.z.resize(cap);
  c.id.resize(cap);
}

// Makes room for `need` output ids, keeping those already written; grows only (geometrically).
void reserve_output(chunk_scratch& c, std::size_t need) {
  if (need <= c.out.size()) return;
  c.out.resize(std::max(need, 2 * c.out.size()));
}

#if PAINTSPH_GRID_AVX2 || PAINTSPH_GRID_AVX2_VARIANT
// For each 8-bit mask, the lanes to keep packed to the front (3 bits each), for _mm256_permutevar8x32_epi32.
struct compress_table {
  std::uint32_t lanes[256];
  constexpr compress_table() : lanes{} {
    for (unsigned m = 0; m < 256; ++m) {
      std::uint32_t packed = 0;
      unsigned k = 0;
      for (unsigned b = 0; b < 8; ++b)
        if (m & (1u << b)) packed |= b << (3 * k++);
      lanes[m] = packed;
    }
  }
};
constexpr compress_table compress_lut{};

// filter() with 8 lanes and a permute compaction. Its distance test is the SSE2 one's, operation for operation
// (no fused multiply-add), so both keep the same candidates.
#if PAINTSPH_GRID_AVX2_VARIANT
__attribute__((target("avx2")))
#endif
std::size_t
filter_avx2(const chunk_scratch& c, real px, real py, real pz, real r2, std::uint32_t* out) noexcept {
  const std::size_t m = c.size;
  std::size_t cnt = 0;
  const __m256 qx = _mm256_set1_ps(px), qy = _mm256_set1_ps(py), qz = _mm256_set1_ps(pz), rr = _mm256_set1_ps(r2);
  const __m256i shifts = _mm256_setr_epi32(0, 3, 6, 9, 12, 15, 18, 21);
  for (std::size_t j = 0; j < m; j += 8) {
    const __m256 dx = _mm256_sub_ps(_mm256_loadu_ps(c.x.data() + j), qx);
    const __m256 dy = _mm256_sub_ps(_mm256_loadu_ps(c.y.data() + j), qy);
    const __m256 dz = _mm256_sub_ps(_mm256_loadu_ps(c.z.data() + j), qz);
    const __m256 d2 = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(dx, dx), _mm256_mul_ps(dy, dy)), _mm256_mul_ps(dz, dz));
    unsigned k = static_cast<unsigned>(_mm256_movemask_ps(_mm256_cmp_ps(d2, rr, _CMP_LT_OQ)));
    if (m - j < 8) k &= (1u << (m - j)) - 1u;
    const __m256i perm =
        _mm256_and_si256(_mm256_srlv_epi32(_mm256_set1_epi32(static_cast<int>(compress_lut.lanes[k])), shifts), _mm256_set1_epi32(7));
    const __m256i ids = _mm256_permutevar8x32_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(c.id.data() + j)), perm);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + cnt), ids);
    cnt += static_cast<std::size_t>(__builtin_popcount(k));
  }
  return cnt;
}
#endif

// Writes the ids of the candidates with squared distance < r2 from p to out (which has m + pad slack);
// returns how many.
std::size_t filter(const chunk_scratch& c, real px, real py, real pz, real r2, std::uint32_t* out) noexcept {
  const std::size_t m = c.size;
  std::size_t cnt = 0;
#if PAINTSPH_GRID_AVX512
  const __m512 qx = _mm512_set1_ps(px), qy = _mm512_set1_ps(py), qz = _mm512_set1_ps(pz), rr = _mm512_set1_ps(r2);
  for (std::size_t j = 0; j < m; j += 16) {
    const __m512 dx = _mm512_sub_ps(_mm512_loadu_ps(c.x.data() + j), qx);
    const __m512 dy = _mm512_sub_ps(_mm512_loadu_ps(c.y.data() + j), qy);
    const __m512 dz = _mm512_sub_ps(_mm512_loadu_ps(c.z.data() + j), qz);
    const __m512 d2 = _mm512_fmadd_ps(dz, dz, _mm512_fmadd_ps(dy, dy, _mm512_mul_ps(dx, dx)));
    __mmask16 k = _mm512_cmp_ps_mask(d2, rr, _CMP_LT_OQ);
    if (m - j < 16) k = static_cast<__mmask16>(k & ((1u << (m - j)) - 1u));
    const __m512i ids = _mm512_maskz_compress_epi32(k, _mm512_loadu_si512(c.id.data() + j));
    _mm512_storeu_si512(out + cnt, ids);
    cnt += static_cast<std::size_t>(__builtin_popcount(k));
  }
#elif PAINTSPH_GRID_AVX2
  cnt = filter_avx2(c, px, py, pz, r2, out);
#elif PAINTSPH_GRID_SSE2
#if PAINTSPH_GRID_AVX2_VARIANT
  static const bool has_avx2 = __builtin_cpu_supports("avx2") != 0;
  if (has_avx2) return filter_avx2(c, px, py, pz, r2, out);
#endif
  // 4-lane tests packed into a 64-bit mask per 64 candidates, then one step per hit (about 15% of them).
  const __m128 qx = _mm_set1_ps(px), qy = _mm_set1_ps(py), qz = _mm_set1_ps(pz), rr = _mm_set1_ps(r2);
  for (std::size_t j0 = 0; j0 < m; j0 += 64) {
    const std::size_t len = std::min<std::size_t>(64, m - j0);
    std::uint64_t mask = 0;
    for (std::size_t t = 0; t < len; t += 4) {
      const __m128 dx = _mm_sub_ps(_mm_loadu_ps(c.x.data() + j0 + t), qx);
      const __m128 dy = _mm_sub_ps(_mm_loadu_ps(c.y.data() + j0 + t), qy);
      const __m128 dz = _mm_sub_ps(_mm_loadu_ps(c.z.data() + j0 + t), qz);
      const __m128 d2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
      mask |= static_cast<std::uint64_t>(_mm_movemask_ps(_mm_cmplt_ps(d2, rr))) << t;
    }
    if (len < 64) mask &= (std::uint64_t{1} << len) - 1u;
    const std::uint32_t* ids = c.id.data() + j0;
    while (mask != 0) {
      out[cnt++] = ids[__builtin_ctzll(mask)];
      mask &= mask - 1;
    }
  }
#else
  // Portable: a distance test the compiler vectorises into a byte mask, then a branch-free compaction.
  constexpr std::size_t tile = 64;
  unsigned char keep[tile];
  for (std::size_t j0 = 0; j0 < m; j0 += tile) {
    const std::size_t len = std::min(tile, m - j0);
    const real* cx = c.x.data() + j0;
    const real* cy = c.y.data() + j0;
    const real* cz = c.z.data() + j0;
    for (std::size_t t = 0; t < len; ++t) {
      const real dx = cx[t] - px, dy = cy[t] - py, dz = cz[t] - pz;
      keep[t] = dx * dx + dy * dy + dz * dz < r2 ? 1 : 0;
    }
    const std::uint32_t* ids = c.id.data() + j0;
    for (std::size_t t = 0; t < len; ++t) {
      out[cnt] = ids[t];
      cnt += keep[t];
    }
  }
#endif
  return cnt;
}

}  // namespace

void uniform_grid::fill_lists(const sorted_queries& q, bool exclude_self, neighbor_lists& out) const {
  const std::size_t n = q.n, cells = cell_count();
  out.offsets.assign(n + 1, 0);
  if (n == 0 || sorted_.empty()) {
    out.indices.clear();
    return;
  }
  const std::size_t valid = q.start[cells];  // sorted queries in real cells; the non-finite ones follow
  const std::size_t chunks = (valid + chunk - 1) / chunk;
  // Never shrunk: a chunk's buffers are kept for the next call.
  if (chunks_.size() < chunks) chunks_.resize(chunks);
  const real r2 = cell_ * cell_;
  const real far = real(4) * cell_;
  const auto dx = static_cast<std::size_t>(dims_.x()), dxy = dx * static_cast<std::size_t>(dims_.y());

  parallel_for_ranges(chunks, 1, [&](std::size_t br_begin, std::size_t br_end) {
    for (std::size_t b = br_begin; b != br_end; ++b) {
      chunk_scratch& cand = chunks_[b];
      std::size_t used = 0;
      reserve_output(cand, chunk * 40 + pad);
      // Room for the most candidates any run can gather, so that a run over fuller cells than the last call's
      // (a moving wall's lattice across the cells) finds it.
      reserve_candidates(cand, std::min<std::size_t>(27 * std::size_t{max_cell_points_}, sorted_.size()));
      const std::size_t kb = b * chunk, ke = std::min(valid, kb + chunk);
      std::size_t k = kb;
      while (k < ke) {
        // The cell whose run holds k, and the part of the run inside this chunk.
        const auto c = static_cast<std::size_t>(std::upper_bound(q.start, q.start + cells + 1, k) - q.start) - 1;
        const std::size_t run_b = k, run_e = std::min<std::size_t>(ke, q.start[c + 1]);
        const ivec3 cc(static_cast<int>(c % dx), static_cast<int>((c / dx) % static_cast<std::size_t>(dims_.y())),
                       static_cast<int>(c / dxy));
        std::size_t total = 0;
        std::size_t m = 0, self_base = 0;
        if (periodic_.any) {
          // The same gather over the wrapped runs, each moved to the image nearest to cell cc. The run of cc
          // itself is unshifted and appears once (at least 3 cells on a periodic axis).
          visit_rows_wrapped(cc, [&](std::uint32_t rb, std::uint32_t re, const vec3&) { total += re - rb; });
          reserve_candidates(cand, total);
          visit_rows_wrapped(cc, [&](std::uint32_t rb, std::uint32_t re, const vec3& shift) {
            const std::size_t len = re - rb;
            if (exclude_self && rb <= run_b && run_b < re) self_base = m + (run_b - rb);
            for (std::size_t t = 0; t < len; ++t) {
              cand.x[m + t] = sx_[rb + t] + shift.x();
              cand.y[m + t] = sy_[rb + t] + shift.y();
              cand.z[m + t] = sz_[rb + t] + shift.z();
            }
            std::memcpy(cand.id.data() + m, sorted_.data() + rb, len * sizeof(std::uint32_t));
            m += len;
          });
        } else {
          visit_rows(cc, [&](std::uint32_t rb, std::uint32_t re) { total += re - rb; });
          reserve_candidates(cand, total);
          // Gather the 9 row ranges into one contiguous buffer (pruning it to the run's box + radius was
          // measured slower than filtering the 30% extra candidates).
          visit_rows(cc, [&](std::uint32_t rb, std::uint32_t re) {
            const std::size_t len = re - rb;
            if (exclude_self && rb <= run_b && run_b < re) self_base = m + (run_b - rb);
            std::memcpy(cand.x.data() + m, sx_.data() + rb, len * sizeof(real));
            std::memcpy(cand.y.data() + m, sy_.data() + rb, len * sizeof(real));
            std::memcpy(cand.z.data() + m, sz_.data() + rb, len * sizeof(real));
            std::memcpy(cand.id.data() + m, sorted_.data() + rb, len * sizeof(std::uint32_t));
            m += len;
          });
        }
        cand.size = m;
        for (std::size_t i = run_b; i < run_e; ++i) {
          reserve_output(cand, used + m + pad);
          const real px = q.x[i], py = q.y[i], pz = q.z[i];
          std::size_t cnt;
          if (exclude_self) {
            // The run's own points are contiguous among the candidates from self_base: move the
            // query's own copy out of its reach (by at least 4 cells, whatever the magnitude of px).
            const std::size_t s = self_base + (i - run_b);
            const real keep = cand.x[s];
            cand.x[s] = px + (std::abs(px) + far);
            cnt = filter(cand, px, py, pz, r2, cand.out.data() + used);
            cand.x[s] = keep;
          } else {
            cnt = filter(cand, px, py, pz, r2, cand.out.data() + used);
          }
          out.offsets[q.id[i] + 1] = static_cast<std::uint32_t>(cnt);
          used += cnt;
        }
        k = run_e;
      }
    }
  });

  for (std::size_t i = 0; i < n; ++i) out.offsets[i + 1] += out.offsets[i];
  reserve_growing(out.indices, out.offsets[n]);
  out.indices.resize(out.offsets[n]);
  parallel_for_ranges(chunks, 1, [&](std::size_t br_begin, std::size_t br_end) {
    for (std::size_t b = br_begin; b != br_end; ++b) {
      const std::uint32_t* src = chunks_[b].out.data();
      const std::size_t ke = std::min(valid, (b + 1) * chunk);
      for (std::size_t i = b * chunk; i < ke; ++i) {
        const std::uint32_t id = q.id[i];
        const std::uint32_t len = out.offsets[id + 1] - out.offsets[id];
        if (len > 0) std::memcpy(out.indices.data() + out.offsets[id], src, len * sizeof(std::uint32_t));  // data() may be null
        src += len;
      }
    }
  });
}

void uniform_grid::build_self_lists(neighbor_lists& out) const {
  // The queries are the indexed points themselves, already sorted: nothing to rebuild.
  const sorted_queries q{sx_.data(), sy_.data(), sz_.data(), cell_start_.data(), sorted_.data(), sorted_.size()};
  fill_lists(q, true, out);
}

void uniform_grid::build_query_lists(std::span<const vec3> queries, neighbor_lists& out) const {
  const std::size_t n = queries.size(), cells = cell_count();
  if (n == 0 || sorted_.empty()) {
    out.offsets.assign(n + 1, 0);
    out.indices.clear();
    return;
  }
  std::vector<std::uint32_t>&keys = q_keys_, &start = q_start_, &order = q_order_;
  keys.resize(n);
  const auto dx = static_cast<std::uint32_t>(dims_.x()), dxy = dx * static_cast<std::uint32_t>(dims_.y());
  parallel_for_ranges(n, chunk, [&](std::size_t r_begin, std::size_t r_end) {
    for (std::size_t i = r_begin; i != r_end; ++i) {
      if (!all_finite(queries[i])) {
        keys[i] = static_cast<std::uint32_t>(cells);
        continue;
      }
      const vec3 p = periodic_.any ? periodic_.wrap(queries[i]) : queries[i];
      const ivec3 c = cell_of(p);
      keys[i] = static_cast<std::uint32_t>(c.z()) * dxy + static_cast<std::uint32_t>(c.y()) * dx + static_cast<std::uint32_t>(c.x());
    }
  });
  detail::counting_sort(keys, cells + 1, start, order, q_hist_, q_sums_);
  std::vector<real>&x = qx_, &y = qy_, &z = qz_;
  x.resize(n);
  y.resize(n);
  z.resize(n);
  parallel_for_ranges(n, chunk, [&](std::size_t r_begin, std::size_t r_end) {
    for (std::size_t k = r_begin; k != r_end; ++k) {
      const vec3 p = periodic_.any ? periodic_.wrap(queries[order[k]]) : queries[order[k]];
      x[k] = p.x();
      y[k] = p.y();
      z[k] = p.z();
    }
  });
  const sorted_queries q{x.data(), y.data(), z.data(), start.data(), order.data(), n};
  fill_lists(q, false, out);
}

}  // namespace neighbor

PAINTSPH_NAMESPACE_END
