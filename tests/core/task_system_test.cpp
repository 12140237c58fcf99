// The parallel loops on a task system (core/parallel.hpp, core/task_system.hpp): every index once, the same
// reduction bits on any task system (and the bits oneTBB's deterministic reduce gave before the task systems
// existed), exceptions carried to the caller, nested loops serial, scopes restored.
#include <catch2/catch.hpp>

#include <atomic>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>
#include <tbb/partitioner.h>

#include "paintsph/core/parallel.hpp"
#include "thread_pool_tasks.hpp"

namespace ps = paintsph;
using ps::real;

namespace {
// oneTBB, the serial task system and a host's pool; under ThreadSanitizer (PAINTSPH_TEST_TSAN) not oneTBB, whose
// hand-overs happen inside the uninstrumented libtbb and so read as races.
std::vector<ps::task_system*> task_systems(test_support::thread_pool_tasks& pool) {
  std::vector<ps::task_system*> all{&ps::serial_task_system(), &pool};
#if !PAINTSPH_TEST_TSAN
  all.push_back(&ps::tbb_task_system());
#endif
  return all;
}

real term(std::size_t i) { return real(1) / static_cast<real>(i % 97 + 1) + real(1e-3) * static_cast<real>(i % 13); }
}  // namespace

TEST_CASE("task systems: a parallel loop visits every index once on every task system", "[core][task_system][threads]") {
  test_support::thread_pool_tasks pool(2);
  ps::task_system* const outer = &ps::current_task_system();
  for (ps::task_system* tasks : task_systems(pool)) {
    const ps::task_scope scope(tasks);
    CHECK(&ps::current_task_system() == tasks);
    for (const std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{255}, std::size_t{256}, std::size_t{257}, std::size_t{10007}}) {
      std::vector<int> hits(n, 0);
      ps::parallel_for_each(n, [&](std::size_t i) { ++hits[i]; });
      CHECK(std::count(hits.begin(), hits.end(), 1) == static_cast<std::ptrdiff_t>(n));
      // Catch2's assertions are not thread-safe: the ranges are checked after the loop.
      std::vector<int> ranges(n, 0);
      ps::parallel_for_ranges(n, 100, [&](std::size_t b, std::size_t e) {
        const bool aligned = b % 100 == 0 && e == std::min(n, b + 100);
        for (std::size_t i = b; i < e; ++i) ranges[i] += aligned ? 1 : 2;
      });
      CHECK(ranges == hits);
    }
  }
  CHECK(&ps::current_task_system() == outer);
}

TEST_CASE("task systems: a reduction gives the same bits on every task system, and oneTBB's deterministic reduce's",
          "[core][task_system][threads]") {
  test_support::thread_pool_tasks pool(2);
  for (const std::size_t n : {std::size_t{0}, std::size_t{7}, std::size_t{256}, std::size_t{257}, std::size_t{1000}, std::size_t{65537}}) {
#if PAINTSPH_TEST_TSAN
    const ps::task_scope serial(ps::serial_task_system());  // the reference; oneTBB is not run under TSan
    const real tbb_sum = ps::parallel_reduce_each(n, real(0), term, [](real a, real b) { return a + b; });
#else
    const real tbb_sum = tbb::parallel_deterministic_reduce(
        tbb::blocked_range<std::size_t>(0, n, ps::parallel_block), real(0),
        [&](const tbb::blocked_range<std::size_t>& r, real acc) {
          for (std::size_t i = r.begin(); i != r.end(); ++i) acc = acc + term(i);
          return acc;
        },
        [](real a, real b) { return a + b; }, tbb::simple_partitioner{});
#endif
    for (ps::task_system* tasks : task_systems(pool)) {
      const ps::task_scope scope(tasks);
      const real sum = ps::parallel_reduce_each(n, real(0), term, [](real a, real b) { return a + b; });
      CHECK(sum == tbb_sum);  // bitwise
    }
  }
}

TEST_CASE("task systems: an exception in a block reaches the caller", "[core][task_system][threads]") {
  test_support::thread_pool_tasks pool(2);
  for (ps::task_system* tasks : task_systems(pool)) {
    const ps::task_scope scope(tasks);
    std::atomic<std::size_t> visited{0};
    CHECK_THROWS_AS(ps::parallel_for_each(4096,
                                          [&](std::size_t i) {
                                            if (i == 300) throw std::runtime_error("block failed");
                                            visited.fetch_add(1, std::memory_order_relaxed);
                                          }),
                    std::runtime_error);
    CHECK(visited.load() < 4096);
    // The task system is usable afterwards.
    CHECK(ps::parallel_reduce_each(
              1000, 0, [](std::size_t) { return 1; }, [](int a, int b) { return a + b; }) == 1000);
  }
}

TEST_CASE("task systems: a loop inside a block runs serially on that thread", "[core][task_system][threads]") {
  test_support::thread_pool_tasks pool(2);
  ps::task_system* const outer = &ps::current_task_system();
  {
    const ps::task_scope scope(pool);
    std::vector<int> inner_serial(16, 0);
    ps::parallel_for_each(
        16,
        [&](std::size_t b) {
          inner_serial[b] = &ps::current_task_system() == &ps::serial_task_system() ? 1 : 0;
          std::vector<int> v(1000, 0);
          ps::parallel_for_each(1000, [&](std::size_t i) { v[i] = 1; });
          inner_serial[b] += std::count(v.begin(), v.end(), 1) == 1000 ? 1 : 0;
        },
        1);
    CHECK(std::count(inner_serial.begin(), inner_serial.end(), 2) == 16);
    CHECK(&ps::current_task_system() == &pool);
  }
  CHECK(&ps::current_task_system() == outer);
  CHECK(pool.worker_count() == 3);
  CHECK(ps::serial_task_system().worker_count() == 1);
  CHECK(ps::tbb_task_system().worker_count() >= 1);
}
