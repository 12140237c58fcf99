#pragma once
/// @file
/// Deterministic parallel loops on the current task system (core/task_system.hpp): a fixed partition of the
/// index range into blocks, so every result is bitwise identical for any task system and any number of threads.

#include <algorithm>
#include <cstddef>
#include <exception>
#include <memory>
#include <mutex>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#include "paintsph/config.hpp"
#include "paintsph/core/error.hpp"
#include "paintsph/core/task_system.hpp"

PAINTSPH_NAMESPACE_BEGIN

/// Block size of the fixed partition (particles per task).
inline constexpr std::size_t parallel_block = 256;

namespace detail {

/// The first exception a block threw, rethrown on the calling thread once run() has returned.
class block_errors {
 public:
  void capture() noexcept {
    const std::lock_guard lock(mutex_);
    if (!error_) error_ = std::current_exception();
  }
  void rethrow() const {
    if (error_) std::rethrow_exception(error_);
  }

 private:
  std::mutex mutex_;
  std::exception_ptr error_;
};

/// Runs f(begin, end) over [0, blocks) blocks on the current task system, or inline when serial.
template <class F>
void run_blocks(std::size_t blocks, F& f) {
  if (blocks == 0) return;
  task_system& tasks = current_task_system();
  if (blocks == 1 || &tasks == &serial_task_system()) {
    f(std::size_t{0}, blocks);
    return;
  }
  struct context {
    F* f;
    block_errors errors;
  } ctx{&f, {}};
  tasks.run(
      blocks,
      [](void* c, std::size_t b, std::size_t e) noexcept {
        auto& x = *static_cast<context*>(c);
        const in_block mark;
#if PAINTSPH_EXCEPTIONS
        try {
          (*x.f)(b, e);
        } catch (...) {
          x.errors.capture();
        }
#else
        (*x.f)(b, e);
#endif
      },
      &ctx);
  ctx.errors.rethrow();
}

/// Per-thread scratch bytes, kept between calls (a reduction's partial results).
inline std::vector<std::max_align_t>& reduce_scratch() {
  thread_local std::vector<std::max_align_t> bytes;
  return bytes;
}

/// Visits the leaves of the bisection of [b, e) into ranges of at most `grain` items (left half floor(m / 2)),
/// left to right.
template <class Leaf>
void for_each_leaf(std::size_t b, std::size_t e, std::size_t grain, Leaf& leaf) {
  if (e - b <= grain) {
    leaf(b, e);
    return;
  }
  const std::size_t m = b + (e - b) / 2;
  for_each_leaf(b, m, grain, leaf);
  for_each_leaf(m, e, grain, leaf);
}

/// Combines leaf values of the bisection of [b, e) pairwise up the tree; value(b, e) gives a leaf's.
template <class T, class Leaf, class Combine>
T combine_tree(std::size_t b, std::size_t e, std::size_t grain, Leaf& value, Combine& combine) {
  if (e - b <= grain) return value(b, e);
  const std::size_t m = b + (e - b) / 2;
  T left = combine_tree<T>(b, m, grain, value, combine);
  T right = combine_tree<T>(m, e, grain, value, combine);
  return combine(std::move(left), std::move(right));
}

}  // namespace detail

/// Calls f(begin, end) over consecutive ranges of `grain` items covering [0, n) (the last may be shorter), in
/// parallel; each call must write only slots owned by its items.
template <class F>
void parallel_for_ranges(std::size_t n, std::size_t grain, F&& f) {
  grain = std::max<std::size_t>(grain, 1);
  auto blocks = [&](std::size_t b0, std::size_t b1) {
    for (std::size_t b = b0; b < b1; ++b) f(b * grain, std::min(n, (b + 1) * grain));
  };
  detail::run_blocks((n + grain - 1) / grain, blocks);
}

/// Calls f(i) for i in [0, n) in parallel, in blocks of `grain` items; each call must write only slots owned by i.
template <class F>
void parallel_for_each(std::size_t n, F&& f, std::size_t grain = parallel_block) {
  parallel_for_ranges(n, grain, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i != e; ++i) f(i);
  });
}

/// Deterministic reduction: combine(identity, f(i)) over [0, n) with a fixed association order. [0, n) is
/// bisected (left half floor(m / 2)) into leaves of at most parallel_block items; each leaf folds its items from
/// `identity` in index order, and the leaves are combined pairwise up the bisection tree (the order oneTBB's
/// parallel_deterministic_reduce with a simple_partitioner uses). T must be copyable.
template <class T, class F, class Combine>
[[nodiscard]] T parallel_reduce_each(std::size_t n, T identity, F&& f, Combine&& combine) {
  static_assert(alignof(T) <= alignof(std::max_align_t), "parallel_reduce_each: over-aligned result type");
  const std::size_t grain = parallel_block;
  auto fold = [&](std::size_t b, std::size_t e) {
    T acc = identity;
    for (std::size_t i = b; i != e; ++i) acc = combine(std::move(acc), f(i));
    return acc;
  };
  task_system& tasks = current_task_system();
  if (n <= grain || &tasks == &serial_task_system()) return detail::combine_tree<T>(0, n, grain, fold, combine);

  // The leaves' bounds and partial results live in this thread's scratch (no allocation once it has grown).
  std::size_t leaves = 0;
  auto count = [&](std::size_t, std::size_t) { ++leaves; };
  detail::for_each_leaf(0, n, grain, count);
  const std::size_t bound_words = (2 * leaves * sizeof(std::size_t) + sizeof(std::max_align_t) - 1) / sizeof(std::max_align_t);
  const std::size_t value_words = (leaves * sizeof(T) + sizeof(std::max_align_t) - 1) / sizeof(std::max_align_t);
  auto& scratch = detail::reduce_scratch();
  if (scratch.size() < bound_words + value_words) scratch.resize(bound_words + value_words);
  auto* const bounds = reinterpret_cast<std::size_t*>(scratch.data());
  T* const values = reinterpret_cast<T*>(scratch.data() + bound_words);
  std::size_t k = 0;
  auto record = [&](std::size_t b, std::size_t e) {
    bounds[2 * k] = b;
    bounds[2 * k + 1] = e;
    ++k;
  };
  detail::for_each_leaf(0, n, grain, record);
  for (std::size_t j = 0; j < leaves; ++j) ::new (static_cast<void*>(values + j)) T(identity);
  struct destroy {
    T* v;
    std::size_t count;
    ~destroy() { std::destroy_n(v, count); }
  } const cleanup{values, leaves};
  auto run = [&](std::size_t l0, std::size_t l1) {
    for (std::size_t l = l0; l < l1; ++l) values[l] = fold(bounds[2 * l], bounds[2 * l + 1]);
  };
  detail::run_blocks(leaves, run);
  std::size_t next = 0;
  auto leaf_value = [&](std::size_t, std::size_t) { return std::move(values[next++]); };
  return detail::combine_tree<T>(0, n, grain, leaf_value, combine);
}

PAINTSPH_NAMESPACE_END
