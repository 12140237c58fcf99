// Splatting microbenchmarks: N particles of a jittered lattice (spacing s = 1 mm, jitter +-0.25 s,
// shuffled order as after many steps), cubic-spline support h = 2 s, splatted onto a node grid covering
// the particle box with G nodes per axis (G = 256 for N = 1M, so the node spacing is about 0.39 s and each
// node gathers about 33 particles).
// Each benchmark is a template over the thread count (1 or 2), so every thread count is its own family
// with its own Complexity(oN) fit. Counters: ns_per_particle, ns_per_node, ns_per_contribution (one
// particle-node kernel evaluation inside the support).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include <tbb/global_control.h>

#include "paintsph/splat/splatter.hpp"

namespace ps = paintsph;
namespace sp = ps::splat;
using ps::real;
using ps::vec3;

namespace {

constexpr real spacing = real(1e-3);
constexpr real rest_density = 1000;

struct scene {
  ps::particle_set set{3};
  sp::grid_spec grid;
  int n_axis = 0;
};

// n_target particles; the grid gets 2.56 nodes per particle spacing (256^3 for 1M particles).
const scene& make_scene(std::size_t n_target) {
  static std::vector<std::pair<std::size_t, scene>> cache;
  for (auto& [n, s] : cache)
    if (n == n_target) return s;
  const int n = std::max(1, static_cast<int>(std::lround(std::cbrt(static_cast<double>(n_target)))));
  std::mt19937 rng(42);
  std::uniform_real_distribution<real> jitter(real(-0.25) * spacing, real(0.25) * spacing);
  std::uniform_real_distribution<real> u(0, 1);
  std::vector<vec3> x;
  x.reserve(static_cast<std::size_t>(n) * static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) x.push_back(spacing * vec3(real(i), real(j), real(k)) + vec3(jitter(rng), jitter(rng), jitter(rng)));
  std::shuffle(x.begin(), x.end(), rng);
  cache.emplace_back(n_target, scene{});
  scene& s = cache.back().second;
  s.n_axis = n;
  s.set.reserve(x.size());
  for (const auto& p : x) s.set.add(p, rest_density * spacing * spacing * spacing, 0);
  for (auto& d : s.set.densities()) d = rest_density;
  for (auto& c : s.set.concentrations()) c = u(rng);
  const int g = static_cast<int>(std::lround(2.56 * n));
  const real lo = -spacing, hi = static_cast<real>(n) * spacing;
  s.grid.origin = vec3::Constant(lo);
  s.grid.spacing = (hi - lo) / static_cast<real>(g - 1);
  s.grid.dims = ps::ivec3(g, g, g);
  return s;
}

void counters(benchmark::State& state, const scene& s, double contributions) {
  const double n = static_cast<double>(s.set.size()), nodes = static_cast<double>(s.grid.node_count());
  const double it = static_cast<double>(state.iterations());
  state.counters["particles"] = n;
  state.counters["grid_nodes_per_axis"] = s.grid.dims.x();
  state.counters["ns_per_particle"] = benchmark::Counter(n * it * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["ns_per_node"] = benchmark::Counter(nodes * it * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["ns_per_contribution"] =
      benchmark::Counter(contributions * it * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetComplexityN(static_cast<benchmark::IterationCount>(n));
}

// Kernel evaluations inside the support (particles within h of a node, summed over nodes), estimated
// from 200 random nodes by brute force, outside the timing.
double count_contributions(const scene& s, real h) {
  std::size_t inside = 0, sampled = 0;
  const auto& x = s.set.positions();
  const real h2 = h * h;
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> ui(0, s.grid.dims.x() - 1);
  for (int sample = 0; sample < 200; ++sample) {
    const vec3 p = s.grid.origin + s.grid.spacing * vec3(real(ui(rng)), real(ui(rng)), real(ui(rng)));
    for (const auto& q : x) inside += (q - p).squaredNorm() < h2 ? 1 : 0;
    ++sampled;
  }
  return static_cast<double>(inside) / static_cast<double>(sampled) * static_cast<double>(s.grid.node_count());
}

template <int threads>
void BM_splat_density_raw(benchmark::State& state) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
  const scene& s = make_scene(static_cast<std::size_t>(state.range(0)));
  sp::splat_settings st;
  st.support = 2 * spacing;
  st.mode = sp::normalization::raw;
  sp::grid3 g(s.grid, 1);
  const auto src = sp::particle_source::of(s.set);
  for (auto _ : state) {
    sp::splat_to_grid(src, sp::field_view::scalar(s.set.densities()), st, g);
    benchmark::DoNotOptimize(g.values().data());
  }
  counters(state, s, count_contributions(s, st.support));
}

template <int threads>
void BM_splat_concentration_shepard_k3(benchmark::State& state) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
  const scene& s = make_scene(static_cast<std::size_t>(state.range(0)));
  sp::splat_settings st;
  st.support = 2 * spacing;
  st.mode = sp::normalization::shepard;
  sp::grid3 g(s.grid, 3);
  const auto src = sp::particle_source::of(s.set);
  for (auto _ : state) {
    sp::splat_to_grid(src, sp::field_view::multi(s.set.concentrations(), 3), st, g);
    benchmark::DoNotOptimize(g.values().data());
  }
  counters(state, s, count_contributions(s, st.support));
}

// The paper pigment map: all N particles projected onto a 1024^2-node plane under them (whole column).
template <int threads>
void BM_splat_plane_k3(benchmark::State& state) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
  const scene& s = make_scene(static_cast<std::size_t>(state.range(0)));
  sp::plane_spec pl;
  pl.origin = vec3::Constant(-spacing);
  pl.u_axis = vec3::UnitX();
  pl.v_axis = vec3::UnitZ();
  pl.dims = {1024, 1024};
  pl.spacing = (static_cast<real>(s.n_axis) + 1) * spacing / 1023;
  sp::splat_settings st;
  st.support = 2 * spacing;
  st.mode = sp::normalization::raw;
  sp::map2 m(pl, 3);
  const auto src = sp::particle_source::of(s.set);
  for (auto _ : state) {
    sp::splat_to_plane(src, sp::field_view::multi(s.set.concentrations(), 3), st, m);
    benchmark::DoNotOptimize(m.values().data());
  }
  state.counters["ns_per_particle"] = benchmark::Counter(static_cast<double>(s.set.size()) * static_cast<double>(state.iterations()) * 1e-9,
                                                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace

// N = 25^3, 50^3, 100^3 particles onto 64^3, 128^3, 256^3 nodes.
BENCHMARK_TEMPLATE(BM_splat_density_raw, 1)
    ->Arg(15625)
    ->Arg(125000)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oN);
BENCHMARK_TEMPLATE(BM_splat_density_raw, 2)
    ->Arg(15625)
    ->Arg(125000)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oN);
BENCHMARK_TEMPLATE(BM_splat_concentration_shepard_k3, 1)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_splat_concentration_shepard_k3, 2)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_splat_plane_k3, 1)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_splat_plane_k3, 2)->Arg(1000000)->Unit(benchmark::kMillisecond);
