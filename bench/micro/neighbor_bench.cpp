// Neighbour-search microbenchmarks: grid build, reorder, CSR list build, enumeration, the library's cubic-spline
// density pass over cached CSR lists (neighbor::density_sum, the compiled loop basic_simulation runs, and
// neighbor::generic_density_sum, the header loop it runs for other kernels and periodic domains) and over
// on-the-fly cells, and the library's symmetric pressure acceleration (compiled and generic).
//
// Input: a jittered lattice of N points (spacing s = 1 mm, jitter +-0.25 s per axis), support h = 2 s,
// about 33 neighbours per particle. Every benchmark is a template over the thread count (1 or 2, set with
// tbb::global_control), so each thread count is its own family with its own Complexity(oN) fit.
// Counters: ns_per_particle and ns_per_pair (wall time, per neighbour pair of the CSR lists).
// BM_goals times the stages inside one iteration and reports their ratios, which is what to compare on a
// shared, noisy machine. BM_density_csr_isa runs one thread with each variant of the
// compiled loops (neighbor::pair_sum_isa: 0 baseline, 1 AVX2, 2 AVX-512) that this CPU has.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <numbers>
#include <numeric>
#include <random>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "paintsph/core/boundary_set.hpp"
#include "paintsph/core/kernels.hpp"
#include "paintsph/core/materials.hpp"
#include "paintsph/core/particle_set.hpp"
#include "paintsph/neighbor/pair_sums.hpp"
#include "paintsph/neighbor/uniform_grid.hpp"
#include "paintsph/pressure/pressure_force.hpp"
#include "paintsph/step_context.hpp"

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

// The library's density pass over CSR lists, fluid only (no boundary particles, one material): the compiled
// loop (neighbor::density_sum) or the generic header loop (neighbor::generic_density_sum).
struct density_pass {
  std::vector<ps::fluid_material> table{ps::fluid_material{}};
  std::vector<std::uint16_t> materials;
  neighbor_lists no_boundary;

  explicit density_pass(std::size_t n) : materials(n, 0) { no_boundary.offsets.assign(n + 1, 0); }

  [[nodiscard]] ps::neighbor::density_inputs inputs(std::span<const vec3> x, std::span<const real> m, const neighbor_lists& l) const {
    return {x, m, &l, {}, {}, &no_boundary, materials, table};
  }
  void compiled(std::span<const vec3> x, std::span<const real> m, const neighbor_lists& l, const ps::kernels::cubic_spline& w,
                std::span<real> rho) const {
    ps::neighbor::density_sum(w, inputs(x, m, l), rho);
  }
  void generic(std::span<const vec3> x, std::span<const real> m, const neighbor_lists& l, const ps::kernels::cubic_spline& w,
               std::span<real> rho) const {
    ps::neighbor::generic_density_sum(w, ps::neighbor::periodic_box{}, inputs(x, m, l), rho);
  }
};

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

// Wall time and process CPU time (all threads) of the timed part of each iteration. On a shared machine the
// CPU time is the robust measure of cost: core-seconds spent, whatever else runs.
struct stopwatch {
  double wall = 0, cpu = 0;
  static double cpu_now() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }
  template <class F>
  void time(F&& f) {
    const auto w0 = std::chrono::steady_clock::now();
    const double c0 = cpu_now();
    f();
    cpu += cpu_now() - c0;
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  }
};

template <class F>
stopwatch run(benchmark::State& state, F&& f) {
  stopwatch sw;
  for (auto _ : state) sw.time(f);
  return sw;
}

// ns_particle, ns_pair: wall time; core_ns_pair: CPU time of all threads per pair (ns per pair per core).
void set_counters(benchmark::State& state, const stopwatch& sw, std::size_t n, std::size_t pairs) {
  const auto it = static_cast<double>(state.iterations());
  state.SetComplexityN(static_cast<benchmark::IterationCount>(n));
  state.counters["ns_particle"] = sw.wall / it * 1e9 / static_cast<double>(n);
  state.counters["core_ns_particle"] = sw.cpu / it * 1e9 / static_cast<double>(n);
  if (pairs > 0) {
    state.counters["ns_pair"] = sw.wall / it * 1e9 / static_cast<double>(pairs);
    state.counters["core_ns_pair"] = sw.cpu / it * 1e9 / static_cast<double>(pairs);
    state.counters["neighbours"] = static_cast<double>(pairs) / static_cast<double>(n);
  }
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
  const stopwatch sw = run(state, [&] {
    g.index(s.x, support, s.domain);
    benchmark::DoNotOptimize(g.cell_order().data());
  });
  set_counters(state, sw, s.x.size(), 0);
}

// The steady state of a simulation that reorders periodically: the input is already nearly in cell order.
template <int Threads>
void BM_grid_index_sorted(benchmark::State& state) {
  tbb::global_control c(tbb::global_control::max_allowed_parallelism, Threads);
  const auto s = make_scene(static_cast<std::size_t>(state.range(0)));
  const auto x = cell_ordered(s);
  uniform_grid g;
  const stopwatch sw = run(state, [&] {
    g.index(x, support, s.domain);
    benchmark::DoNotOptimize(g.cell_order().data());
  });
  set_counters(state, sw, x.size(), 0);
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
  const stopwatch sw = run(state, [&] {
    p.reorder(order);  // the same random-access permutation every time (the set starts shuffled)
    benchmark::DoNotOptimize(p.positions().data());
  });
  set_counters(state, sw, s.x.size(), 0);
}

template <int Threads>
void BM_morton_order(benchmark::State& state) {
  tbb::global_control c(tbb::global_control::max_allowed_parallelism, Threads);
  const auto s = make_scene(static_cast<std::size_t>(state.range(0)));
  uniform_grid g;
  g.index(s.x, support, s.domain);
  const stopwatch sw = run(state, [&] {
    auto order = g.morton_order();
    benchmark::DoNotOptimize(order.data());
  });
  set_counters(state, sw, s.x.size(), 0);
}

template <int Threads>
void BM_build_self_lists(benchmark::State& state) {
  tbb::global_control c(tbb::global_control::max_allowed_parallelism, Threads);
  const auto s = make_scene(static_cast<std::size_t>(state.range(0)));
  const auto x = cell_ordered(s);
  uniform_grid g;
  g.index(x, support, s.domain);
  neighbor_lists l;
  g.build_self_lists(l);  // untimed first build: the lists' storage exists, as in a running simulation
  const stopwatch sw = run(state, [&] {
    g.build_self_lists(l);
    benchmark::DoNotOptimize(l.indices.data());
  });
  set_counters(state, sw, x.size(), l.pairs());
}

template <int Threads>
void BM_build_query_lists(benchmark::State& state) {
  tbb::global_control c(tbb::global_control::max_allowed_parallelism, Threads);
  const auto s = make_scene(static_cast<std::size_t>(state.range(0)));
  const auto x = cell_ordered(s);
  uniform_grid g;
  g.index(x, support, s.domain);
  neighbor_lists l;
  g.build_query_lists(x, l);  // untimed first build: the lists' storage exists, as in a running simulation
  const stopwatch sw = run(state, [&] {
    g.build_query_lists(x, l);
    benchmark::DoNotOptimize(l.indices.data());
  });
  set_counters(state, sw, x.size(), l.pairs());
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
  const stopwatch sw = run(state, [&] {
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
  });
  set_counters(state, sw, x.size(), l.pairs());
}

template <int Threads>
void BM_enumerate_cells(benchmark::State& state) {
  tbb::global_control c(tbb::global_control::max_allowed_parallelism, Threads);
  const auto s = make_scene(static_cast<std::size_t>(state.range(0)));
  const auto x = cell_ordered(s);
  uniform_grid g;
  g.index(x, support, s.domain);
  std::vector<std::uint32_t> out(x.size());
  const stopwatch sw = run(state, [&] {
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
  });
  set_counters(state, sw, x.size(), self_pairs(x, s.domain));
}

// A cell-ordered lattice of n particles of the rest mass with its CSR self lists: what the density benchmarks sum over.
struct csr_lattice {
  std::vector<vec3> x;
  std::vector<real> m, rho;
  ps::kernels::cubic_spline w{support};
  neighbor_lists l;
  explicit csr_lattice(std::size_t n) {
    const auto s = make_scene(n);
    x = cell_ordered(s);
    m.assign(x.size(), rest_density * spacing * spacing * spacing);
    rho.resize(x.size());
    uniform_grid g;
    g.index(x, support, s.domain);
    g.build_self_lists(l);
  }
};

// The density pass over CSR lists: the library's compiled loop (Generic false) or the generic single-accumulator
// loop (the library's loop before the compiled one).
template <int Threads, bool Generic>
void density_csr(benchmark::State& state) {
  tbb::global_control c(tbb::global_control::max_allowed_parallelism, Threads);
  csr_lattice k(static_cast<std::size_t>(state.range(0)));
  const density_pass pass(k.x.size());
  const stopwatch sw = run(state, [&] {
    if constexpr (Generic)
      pass.generic(k.x, k.m, k.l, k.w, k.rho);
    else
      pass.compiled(k.x, k.m, k.l, k.w, k.rho);
    benchmark::DoNotOptimize(k.rho.data());
  });
  set_counters(state, sw, k.x.size(), k.l.pairs());
}
template <int Threads>
void BM_density_csr(benchmark::State& state) {
  density_csr<Threads, false>(state);
}
template <int Threads>
void BM_density_csr_generic(benchmark::State& state) {
  density_csr<Threads, true>(state);
}

// The compiled density pass with variant Isa (neighbor::pair_sum_isa), one thread; skipped when the CPU lacks it.
template <int Isa>
void BM_density_csr_isa(benchmark::State& state) {
  const auto isa = static_cast<ps::neighbor::pair_sum_isa>(Isa);
  if (!ps::neighbor::pair_sum_isa_available(isa)) {
    state.SkipWithError("this CPU lacks the variant");
    return;
  }
  tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
  csr_lattice k(static_cast<std::size_t>(state.range(0)));
  const density_pass pass(k.x.size());
  const auto previous = ps::neighbor::current_pair_sum_isa();
  ps::neighbor::set_pair_sum_isa(isa);
  const stopwatch sw = run(state, [&] {
    pass.compiled(k.x, k.m, k.l, k.w, k.rho);
    benchmark::DoNotOptimize(k.rho.data());
  });
  ps::neighbor::set_pair_sum_isa(previous);
  set_counters(state, sw, k.x.size(), k.l.pairs());
}

// The symmetric pressure acceleration (pressure/pressure_force.hpp) over CSR lists, fluid only, with pressures of a
// compressed state: the compiled loop (Generic false) or the generic one.
template <int Threads, bool Generic>
void BM_pressure_csr(benchmark::State& state) {
  tbb::global_control c(tbb::global_control::max_allowed_parallelism, Threads);
  const auto s = make_scene(static_cast<std::size_t>(state.range(0)));
  const auto x = cell_ordered(s);
  ps::particle_set f(2);
  f.reserve(x.size());
  for (const auto& p : x) f.add(p, rest_density * spacing * spacing * spacing, 0);
  ps::boundary_set b;
  const ps::kernels::cubic_spline w(support);
  uniform_grid g;
  g.index(x, support, s.domain);
  neighbor_lists l;
  g.build_self_lists(l);
  const density_pass pass(x.size());
  pass.compiled(f.positions(), f.masses(), l, w, f.densities());
  for (std::size_t i = 0; i < f.size(); ++i) f.pressures()[i] = real(1000) * (f.densities()[i] / rest_density - real(0.9));
  std::vector<vec3> accel(x.size(), vec3::Zero());
  std::vector<std::uint8_t> remove(x.size(), 0);
  ps::step_report report;
  const ps::step_context<ps::kernels::cubic_spline> ctx{f,     b,      l,          pass.no_boundary, pass.table, {},           w,
                                                        accel, remove, real(1e-4), spacing,          real(0),    vec3::Zero(), report};
  std::vector<vec3> a(x.size());
  const auto xs = f.positions();
  const auto m = f.masses();
  const auto p = f.pressures();
  const auto rho = f.densities();
  const stopwatch sw = run(state, [&] {
    if constexpr (Generic) {
      ps::parallel_for_each(a.size(), [&](std::size_t i) { a[i] = ps::pressure::symmetric_pressure_acceleration(ctx, i, xs, m, p, rho); });
    } else {
      ps::pressure::pressure_accelerations(ctx, xs, m, p, rho, {}, a, false);
    }
    benchmark::DoNotOptimize(a.data());
  });
  set_counters(state, sw, x.size(), l.pairs());
}
template <int Threads>
void BM_pressure_csr_compiled(benchmark::State& state) {
  BM_pressure_csr<Threads, false>(state);
}
template <int Threads>
void BM_pressure_csr_generic(benchmark::State& state) {
  BM_pressure_csr<Threads, true>(state);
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
  const stopwatch sw = run(state, [&] {
    density_cells(x, m, g, w, rho);
    benchmark::DoNotOptimize(rho.data());
  });
  set_counters(state, sw, x.size(), self_pairs(x, s.domain));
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
  // One untimed round first, so that the lists' storage exists (as in a running simulation).
  g.index(p.positions(), support, s.domain);
  g.build_self_lists(l);
  const density_pass pass(p.size());
  pass.compiled(p.positions(), p.masses(), l, w, p.densities());
  stopwatch t_index, t_reorder, t_lists, t_density;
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
    t_index.time([&] { g.index(p.positions(), support, s.domain); });
    t_reorder.time([&] {
      p.reorder(g.cell_order());
      g.renumber(g.cell_order());
    });
    t_lists.time([&] { g.build_self_lists(l); });
    t_density.time([&] { pass.compiled(p.positions(), p.masses(), l, w, p.densities()); });
    benchmark::DoNotOptimize(p.densities().data());
  }
  const double it = static_cast<double>(state.iterations());
  const double n = static_cast<double>(p.size()), pairs = static_cast<double>(l.pairs());
  state.SetComplexityN(static_cast<benchmark::IterationCount>(p.size()));
  state.counters["index_ms"] = t_index.wall / it * 1e3;
  state.counters["reorder_ms"] = t_reorder.wall / it * 1e3;
  state.counters["lists_ms"] = t_lists.wall / it * 1e3;
  state.counters["density_ms"] = t_density.wall / it * 1e3;
  state.counters["index_cpu_ms"] = t_index.cpu / it * 1e3;
  state.counters["reorder_cpu_ms"] = t_reorder.cpu / it * 1e3;
  state.counters["lists_cpu_ms"] = t_lists.cpu / it * 1e3;
  state.counters["density_cpu_ms"] = t_density.cpu / it * 1e3;
  // Goal (a): index + reorder <= 1.5 density passes, by wall time and by CPU time (core-seconds).
  state.counters["a_ratio"] = (t_index.wall + t_reorder.wall) / t_density.wall;
  state.counters["a_ratio_cpu"] = (t_index.cpu + t_reorder.cpu) / t_density.cpu;
  // The CSR build in density passes.
  state.counters["lists_ratio"] = t_lists.wall / t_density.wall;
  state.counters["lists_ratio_cpu"] = t_lists.cpu / t_density.cpu;
  // Goal (b): <= 3 ns per pair per core: wall time x threads, and CPU time of all threads.
  state.counters["b_ns_pair_core"] = t_density.wall / it * 1e9 * Threads / pairs;
  state.counters["b_core_ns_pair_cpu"] = t_density.cpu / it * 1e9 / pairs;
  state.counters["neighbours"] = pairs / n;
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
PAINTSPH_NEIGHBOR_BENCH(BM_grid_index_sorted);
PAINTSPH_NEIGHBOR_BENCH(BM_reorder);
PAINTSPH_NEIGHBOR_BENCH(BM_morton_order);
PAINTSPH_NEIGHBOR_BENCH(BM_build_self_lists);
PAINTSPH_NEIGHBOR_BENCH(BM_build_query_lists);
PAINTSPH_NEIGHBOR_BENCH(BM_enumerate_csr);
PAINTSPH_NEIGHBOR_BENCH(BM_enumerate_cells);
PAINTSPH_NEIGHBOR_BENCH(BM_density_csr);
PAINTSPH_NEIGHBOR_BENCH(BM_density_csr_generic);
PAINTSPH_NEIGHBOR_BENCH(BM_pressure_csr_compiled);
PAINTSPH_NEIGHBOR_BENCH(BM_pressure_csr_generic);
#define PAINTSPH_ISA_BENCH(fn, isa) \
  BENCHMARK_TEMPLATE(fn, isa)->RangeMultiplier(10)->Range(10000, 1000000)->UseRealTime()->Unit(benchmark::kMillisecond)
PAINTSPH_ISA_BENCH(BM_density_csr_isa, 0);
PAINTSPH_ISA_BENCH(BM_density_csr_isa, 1);
PAINTSPH_ISA_BENCH(BM_density_csr_isa, 2);
PAINTSPH_NEIGHBOR_BENCH(BM_density_cells);
PAINTSPH_NEIGHBOR_BENCH(BM_goals);

}  // namespace
