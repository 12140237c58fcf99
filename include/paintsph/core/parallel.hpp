#pragma once
/// @file
/// Deterministic parallel loops: a fixed partition of the index range into blocks, so every result is
/// bitwise identical for any number of threads.

#include <cstddef>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/partitioner.h>

#include "paintsph/config.hpp"

PAINTSPH_NAMESPACE_BEGIN

/// Block size of the fixed partition (particles per task).
inline constexpr std::size_t parallel_block = 256;

/// Calls f(i) for i in [0, n) in parallel; each call must write only slots owned by i.
template <class F>
void parallel_for_each(std::size_t n, F&& f) {
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, n, parallel_block),
      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) f(i);
      },
      tbb::simple_partitioner{});
}

/// Deterministic reduction: combine(identity, f(i)) over [0, n) with a fixed association order.
template <class T, class F, class Combine>
[[nodiscard]] T parallel_reduce_each(std::size_t n, T identity, F&& f, Combine&& combine) {
  return tbb::parallel_deterministic_reduce(
      tbb::blocked_range<std::size_t>(0, n, parallel_block), identity,
      [&](const tbb::blocked_range<std::size_t>& r, T acc) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) acc = combine(acc, f(i));
        return acc;
      },
      combine, tbb::simple_partitioner{});
}

PAINTSPH_NAMESPACE_END
