#include "counting_sort.hpp"

#include <algorithm>

#include "paintsph/core/parallel.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace neighbor::detail {

namespace {
constexpr std::size_t bucket_block = 4096;  // buckets per task of the column scan
constexpr std::size_t min_chunk = 65536;    // fewer points per chunk are not worth a histogram row
constexpr std::size_t max_chunks = 8;       // enough for a few cores; more rows cost zeroing and scanning
}  // namespace

void counting_sort(std::span<const std::uint32_t> keys, std::size_t buckets, std::vector<std::uint32_t>& start,
                   std::vector<std::uint32_t>& order, std::vector<std::uint32_t>& scratch, std::vector<std::uint64_t>& sums) {
  const std::size_t n = keys.size();
  // The histogram rows cost chunks * buckets; keep that within the number of points so that a sparse grid
  // (many more cells than points) falls back to one chunk.
  std::size_t chunks = std::min(max_chunks, n / min_chunk);
  while (chunks > 1 && chunks * buckets > n) chunks /= 2;
  chunks = std::max<std::size_t>(chunks, 1);
  const std::size_t per = (n + chunks - 1) / std::max<std::size_t>(chunks, 1);

  scratch.resize(chunks * buckets);
  std::uint32_t* const hist = scratch.data();
  parallel_for_ranges(chunks, 1, [&](std::size_t r_begin, std::size_t r_end) {
    for (std::size_t t = r_begin; t != r_end; ++t) {
      std::uint32_t* row = hist + t * buckets;
      std::fill(row, row + buckets, 0u);
      const std::size_t e = std::min(n, (t + 1) * per);
      for (std::size_t i = t * per; i < e; ++i) ++row[keys[i]];
    }
  });

  // Column scan: row t of bucket b becomes the number of points of b in chunks before t; start[b + 1]
  // the count of b. Then the prefix over buckets, block sums first.
  start.resize(buckets + 1);
  start[0] = 0;
  const std::size_t nblocks = (buckets + bucket_block - 1) / bucket_block;
  sums.assign(nblocks + 1, 0);
  std::uint64_t* const block_sum = sums.data();
  parallel_for_ranges(nblocks, 1, [&](std::size_t r_begin, std::size_t r_end) {
    for (std::size_t blk = r_begin; blk != r_end; ++blk) {
      const std::size_t b0 = blk * bucket_block, len = std::min(buckets, b0 + bucket_block) - b0;
      // The running total of bucket b0 + b over the chunks is kept in start[b0 + b + 1] (its final value).
      std::uint32_t* const total = start.data() + b0 + 1;
      std::fill(total, total + len, 0u);
      for (std::size_t t = 0; t < chunks; ++t) {
        std::uint32_t* row = hist + t * buckets + b0;
        for (std::size_t b = 0; b < len; ++b) {
          const std::uint32_t v = row[b];
          row[b] = total[b];
          total[b] += v;
        }
      }
      std::uint64_t s = 0;
      for (std::size_t b = 0; b < len; ++b) s += total[b];
      block_sum[blk + 1] = s;
    }
  });
  for (std::size_t blk = 0; blk < nblocks; ++blk) block_sum[blk + 1] += block_sum[blk];
  parallel_for_ranges(nblocks, 1, [&](std::size_t r_begin, std::size_t r_end) {
    for (std::size_t blk = r_begin; blk != r_end; ++blk) {
      const std::size_t b0 = blk * bucket_block, b1 = std::min(buckets, b0 + bucket_block);
      auto run = static_cast<std::uint32_t>(block_sum[blk]);
      for (std::size_t b = b0; b < b1; ++b) {
        run += start[b + 1];
        start[b + 1] = run;
      }
    }
  });

  order.resize(n);
  parallel_for_ranges(chunks, 1, [&](std::size_t r_begin, std::size_t r_end) {
    for (std::size_t t = r_begin; t != r_end; ++t) {
      std::uint32_t* row = hist + t * buckets;
      const std::size_t e = std::min(n, (t + 1) * per);
      for (std::size_t i = t * per; i < e; ++i) {
        const std::uint32_t k = keys[i];
        order[start[k] + row[k]++] = static_cast<std::uint32_t>(i);
      }
    }
  });
}

}  // namespace neighbor::detail

PAINTSPH_NAMESPACE_END
