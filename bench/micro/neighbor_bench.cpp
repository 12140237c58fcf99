// Neighbour-search microbenchmarks: grid build, reorder, CSR list build, enumeration, and a cubic-spline
// density pass over cached CSR lists and over on-the-fly cells.
//
// Input: a jittered lattice of N points (spacing s = 1 mm, jitter +-0.25 s per axis), support h = 2 s,
// about 33 neighbours per particle. Every benchmark is a template over the thread count (1 or 2, set with
// tbb::global_control), so each thread count is its own family with its own Complexity(oN) fit.
// Counters: ns_per_particle and ns_per_pair (wall time, per neighbour pair of the CSR lists).
// BM_goals times the stages inside one iteration and reports their ratios, which is what to compare on a
// shared, noisy machine.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "paintsph/core/kernels.hpp"
#include "paintsph/core/particle_set.hpp"
#include "paintsph/neighbor/uniform_grid.hpp"

namespace ps = paintsph;
using ps::real;
using ps::vec3;
using ps::neighbor::neighbor_lists;
using ps::neighbor::uniform_grid;

namespace {

constexpr real spacing = real(1e-3);
constexpr real support = 2 * spacing;
constexpr real rest_density = 1000;

struct scene {
  std::vector<vec3> x;  // shuffled order (as a simulation leaves them after many steps)
  ps::aabb domain;
};

scene make_scene(std::size_t n_target) {
  const int n = std::max(1, static_cast<int>(std::lround(std::cbrt(static_cast<double>(n_target)))));
  std::mt19937 rng(42);
  std::uniform_real_distribution<real> jitter(real(-0.25) * spacing, real(0.25) * spacing);
  scene s;
  s.x.reserve(static_cast<std::size_t>(n) * static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        s.x.emplace_back(real(i) * spacing + jitter(rng), real(j) * spacing + jitter(rng), real(k) * spacing + jitter(rng));
  std::shuffle(s.x.begin(), s.x.end(), rng);
  const real ext = static_cast<real>(n) * spacing;
  s.domain = ps::aabb{vec3::Constant(-spacing), vec3::Constant(ext + spacing)};
  return s;
}

// Cell-ordered copy of a scene (the state after the solver's periodic reorder).
std::vector<vec3> cell_ordered(const scene& s) {
  uniform_grid g;
  g.index(s.x, support, s.domain);
  std::vector<vec3> y(s.x.size());
  for (std::size_t k = 0; k < y.size(); ++k) y[k] = s.x[g.cell_order()[k]];
  return y;
}

constexpr std::size_t block = 1024;

// rho_i = sum_j m_j W(|x_i - x_j|), self included; gather form over fixed blocks.
void density_csr(std::span<const vec3> x, std::span<const real> m, const neighbor_lists& l, const ps::kernels::cubic_spline& w,
                 std::span<real> rho) {
  const real w0 = w.value(0);
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, x.size(), block),
      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          const real xi = x[i].x(), yi = x[i].y(), zi = x[i].z();
          real sum = m[i] * w0;
          for (const std::uint32_t j : l.of(i)) {
            const real dx = xi - x[j].x(), dy = yi - x[j].y(), dz = zi - x[j].z();
            sum += m[j] * w.value(std::sqrt(dx * dx + dy * dy + dz * dz));
          }
          rho[i] = sum;
        }
      },
      tbb::simple_partitioner{});
}

void density_cells(std::span<const vec3> x, std::span<const real> m, const uniform_grid& g, const ps::kernels::cubic_spline& w,
                   std::span<real> rho) {
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, x.size(), block),
      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          const vec3 xi = x[i];
          real sum = 0;
          g.for_each_near(xi, w.support(), [&](std::uint32_t j) { sum += m[j] * w.value((xi - x[j]).norm()); });
          rho[i] = sum;
        }
      },
      tbb::simple_partitioner{});
}

void set_counters(benchmark::State& state, std::size_t n, std::size_t pairs) {
  const auto it = static_cast<double>(state.iterations());
  state.SetComplexityN(static_cast<benchmark::IterationCount>(n));
  state.counters["ns_per_particle"] =
      benchmark::Counter(it * static_cast<double>(n) * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  if (pairs > 0)
    state.counters["ns_per_pair"] =
        benchmark::Counter(it * static_cast<double>(pairs) * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["neighbours"] = static_cast<double>(pairs) / static_cast<double>(n);
}

std::size_t self_pairs(std::span<const vec3> x, const ps::aabb& d) {
  uniform_grid g;
  g.index(x, support, d);
  neighbor_lists l;
  g.build_self_lists(l);
  return l.pairs();
}

template <int Threads>
void BM_grid_index(benchmark::State& state) {
  tbb::global_control c(tbb::global_control::max_allowed_parallelism, Threads);
  const auto s = make_scene(static_cast<std::size_t>(state.range(0)));
  uniform_grid g;
  for (auto _ : state) {
    g.index(s.x, support, s.domain);
    benchmark::DoNotOptimize(g.cell_order().data());
  }
  set_counters(state, s.x.size(), 0);
}

template <int Threads>
void BM_reorder(benchmark::State& state) {
  tbb::global_control c(tbb::global_control::max_allowed_parallelism, Threads);
  const auto s = make_scene(static_cast<std::size_t>(state.range(0)));
  ps::particle_set p(2);
  p.reserve(s.x.size());
  for (const auto& x : s.x) p.add(x, rest_density * spacing * spacing * spacing, 0);
  uniform_grid g;
  g.index(p.positions(), support, s.domain);
  const std::vector<std::uint32_t> order(g.cell_order().begin(), g.cell_order().end());
  for (auto _ : state) {
    p.reorder(order);  // the same random-access permutation every time (the set starts shuffled)
    benchmark::DoNotOptimize(p.positions().data());
  }
  set_counters(state, s.x.size(), 0);
}

template <int Threads>
void BM_morton_order(benchmark::State& state) {
  tbb::global_control c(tbb::global_control::max_allowed_parallelism, Threads);
  const auto s = make_scene(static_cast<std::size_t>(state.range(0)));
  uniform_grid g;
  g.index(s.x, support, s.domain);
  for (auto _ : state) {
    auto order = g.morton_order();
    benchmark::DoNotOptimize(order.data());
  }
  set_counters(state, s.x.size(), 0);
}

template <int Threads>
void BM_build_self_lists(benchmark::State& state) {
  tbb::global_control c(tbb::global_control::max_allowed_parallelism, Threads);
  const auto s = make_scene(static_cast<std::size_t>(state.range(0)));
  const auto x = cell_ordered(s);
  uniform_grid g;
  g.index(x, support, s.domain);
  neighbor_lists l;
  for (auto _ : state) {
    g.build_self_lists(l);
    benchmark::DoNotOptimize(l.indices.data());
  }
  set_counters(state, x.size(), l.pairs());
}

template <int Threads>
void BM_build_query_lists(benchmark::State& state) {
  tbb::global_control c(tbb::global_control::max_allowed_parallelism, Threads);
  const auto s = make_scene(static_cast<std::size_t>(state.range(0)));
  const auto x = cell_ordered(s);
  uniform_grid g;
  g.index(x, support, s.domain);
  neighbor_lists l;
  for (auto _ : state) {
    g.build_query_lists(x, l);
    benchmark::DoNotOptimize(l.indices.data());
  }
  set_counters(state, x.size(), l.pairs());
}

template <int Threads>
void BM_enumerate_csr(benchmark::State& state) {
  tbb::global_control c(tbb::global_control::max_allowed_parallelism, Threads);
  const auto s = make_scene(static_cast<std::size_t>(state.range(0)));
  const auto x = cell_ordered(s);
  uniform_grid g;
  g.index(x, support, s.domain);
  neighbor_lists l;
  g.build_self_lists(l);
  std::vector<std::uint32_t> out(x.size());
  for (auto _ : state) {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, x.size(), block),
        [&](const tbb::blocked_range<std::size_t>& r) {
          for (std::size_t i = r.begin(); i != r.end(); ++i) {
            std::uint32_t acc = 0;
            for (const std::uint32_t j : l.of(i)) acc += j;
            out[i] = acc;
          }
        },
        tbb::simple_partitioner{});
    benchmark::DoNotOptimize(out.data());
  }
  set_counters(state, x.size(), l.pairs());
}

template <int Threads>
void BM_enumerate_cells(benchmark::State& state) {
  tbb::global_control c(tbb::global_control::max_allowed_parallelism, Threads);
  const auto s = make_scene(static_cast<std::size_t>(state.range(0)));
  const auto x = cell_ordered(s);
  uniform_grid g;
  g.index(x, support, s.domain);
  std::vector<std::uint32_t> out(x.size());
  for (auto _ : state) {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, x.size(), block),
        [&](const tbb::blocked_range<std::size_t>& r) {
          for (std::size_t i = r.begin(); i != r.end(); ++i) {
            std::uint32_t acc = 0;
            g.for_each_near(x[i], support, [&](std::uint32_t j) { acc += j; });
            out[i] = acc;
          }
        },
        tbb::simple_partitioner{});
    benchmark::DoNotOptimize(out.data());
  }
  set_counters(state, x.size(), self_pairs(x, s.domain));
}

template <int Threads>
void BM_density_csr(benchmark::State& state) {
  tbb::global_control c(tbb::global_control::max_allowed_parallelism, Threads);
  const auto s = make_scene(static_cast<std::size_t>(state.range(0)));
  const auto x = cell_ordered(s);
  const std::vector<real> m(x.size(), rest_density * spacing * spacing * spacing);
  std::vector<real> rho(x.size());
  const ps::kernels::cubic_spline w(support);
  uniform_grid g;
  g.index(x, support, s.domain);
  neighbor_lists l;
  g.build_self_lists(l);
  for (auto _ : state) {
    density_csr(x, m, l, w, rho);
    benchmark::DoNotOptimize(rho.data());
  }
  set_counters(state, x.size(), l.pairs());
}

template <int Threads>
void BM_density_cells(benchmark::State& state) {
  tbb::global_control c(tbb::global_control::max_allowed_parallelism, Threads);
  const auto s = make_scene(static_cast<std::size_t>(state.range(0)));
  const auto x = cell_ordered(s);
  const std::vector<real> m(x.size(), rest_density * spacing * spacing * spacing);
  std::vector<real> rho(x.size());
  const ps::kernels::cubic_spline w(support);
  uniform_grid g;
  g.index(x, support, s.domain);
  for (auto _ : state) {
    density_cells(x, m, g, w, rho);
    benchmark::DoNotOptimize(rho.data());
  }
  set_counters(state, x.size(), self_pairs(x, s.domain));
}

// The goals, timed stage by stage inside each iteration so that their ratios come from the same moments:
// (a) index + reorder (cell order, all fields) vs one density pass over CSR lists;
// (b) ns per neighbour pair per core of that density pass; and the CSR build in density passes.
template <int Threads>
void BM_goals(benchmark::State& state) {
  tbb::global_control c(tbb::global_control::max_allowed_parallelism, Threads);
  const auto s = make_scene(static_cast<std::size_t>(state.range(0)));
  ps::particle_set p(2);
  p.reserve(s.x.size());
  for (const auto& x : s.x) p.add(x, rest_density * spacing * spacing * spacing, 0);
  const ps::kernels::cubic_spline w(support);
  uniform_grid g;
  neighbor_lists l;
  double t_index = 0, t_reorder = 0, t_lists = 0, t_density = 0;
  using clock = std::chrono::steady_clock;
  auto secs = [](clock::time_point a, clock::time_point b) { return std::chrono::duration<double>(b - a).count(); };
  std::mt19937 rng(1);
  for (auto _ : state) {
    state.PauseTiming();
    {  // start every iteration from a shuffled set, as after many steps without reordering
      std::vector<std::uint32_t> shuffle(p.size());
      std::iota(shuffle.begin(), shuffle.end(), 0u);
      std::shuffle(shuffle.begin(), shuffle.end(), rng);
      p.reorder(shuffle);
    }
    state.ResumeTiming();
    const auto t0 = clock::now();
    g.index(p.positions(), support, s.domain);
    const auto t1 = clock::now();
    p.reorder(g.cell_order());
    g.renumber(g.cell_order());
    const auto t2 = clock::now();
    g.build_self_lists(l);
    const auto t3 = clock::now();
    density_csr(p.positions(), p.masses(), l, w, p.densities());
    const auto t4 = clock::now();
    benchmark::DoNotOptimize(p.densities().data());
    t_index += secs(t0, t1);
    t_reorder += secs(t1, t2);
    t_lists += secs(t2, t3);
    t_density += secs(t3, t4);
  }
  const double it = static_cast<double>(state.iterations());
  const double n = static_cast<double>(p.size());
  state.SetComplexityN(static_cast<benchmark::IterationCount>(p.size()));
  state.counters["index_ms"] = t_index / it * 1e3;
  state.counters["reorder_ms"] = t_reorder / it * 1e3;
  state.counters["lists_ms"] = t_lists / it * 1e3;
  state.counters["density_ms"] = t_density / it * 1e3;
  state.counters["a_ratio"] = (t_index + t_reorder) / t_density;                                       // goal (a): <= 1.5
  state.counters["lists_ratio"] = t_lists / t_density;                                                 // CSR build in density passes
  state.counters["b_ns_pair_core"] = t_density / it * 1e9 * Threads / static_cast<double>(l.pairs());  // goal (b): <= 3
  state.counters["neighbours"] = static_cast<double>(l.pairs()) / n;
}

#define PAINTSPH_NEIGHBOR_BENCH(fn)   \
  BENCHMARK_TEMPLATE(fn, 1)           \
      ->RangeMultiplier(10)           \
      ->Range(10000, 1000000)         \
      ->UseRealTime()                 \
      ->Unit(benchmark::kMillisecond) \
      ->Complexity(benchmark::oN);    \
  BENCHMARK_TEMPLATE(fn, 2)           \
      ->RangeMultiplier(10)           \
      ->Range(10000, 1000000)         \
      ->UseRealTime()                 \
      ->Unit(benchmark::kMillisecond) \
      ->Complexity(benchmark::oN)

PAINTSPH_NEIGHBOR_BENCH(BM_grid_index);
PAINTSPH_NEIGHBOR_BENCH(BM_reorder);
PAINTSPH_NEIGHBOR_BENCH(BM_morton_order);
PAINTSPH_NEIGHBOR_BENCH(BM_build_self_lists);
PAINTSPH_NEIGHBOR_BENCH(BM_build_query_lists);
PAINTSPH_NEIGHBOR_BENCH(BM_enumerate_csr);
PAINTSPH_NEIGHBOR_BENCH(BM_enumerate_cells);
PAINTSPH_NEIGHBOR_BENCH(BM_density_csr);
PAINTSPH_NEIGHBOR_BENCH(BM_density_cells);
PAINTSPH_NEIGHBOR_BENCH(BM_goals);

}  // namespace
