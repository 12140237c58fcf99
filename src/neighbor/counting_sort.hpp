#pragma once
// Internal: the parallel, deterministic counting sort shared by uniform_grid::index() and the query lists.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "paintsph/config.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace neighbor::detail {

// Stable counting sort of keys in [0, buckets): order[k] is the index with the k-th smallest (key, index),
// start[b] the first k of bucket b (size buckets + 1). The points are cut into a number of chunks that
// depends only on (keys.size(), buckets); each chunk counts into its own histogram row, a column scan
// turns the rows into per-chunk cursors, and each chunk scatters its own points. The result is that of
// the sequential stable sort, so it does not depend on the thread count. `scratch` and `sums` are reused
// storage: a sort no larger than an earlier one with the same vectors allocates nothing.
void counting_sort(std::span<const std::uint32_t> keys, std::size_t buckets, std::vector<std::uint32_t>& start,
                   std::vector<std::uint32_t>& order, std::vector<std::uint32_t>& scratch, std::vector<std::uint64_t>& sums);

}  // namespace neighbor::detail

PAINTSPH_NAMESPACE_END
