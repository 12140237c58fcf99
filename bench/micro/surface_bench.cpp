// Surface-extraction microbenchmarks: about 100k particles (spacing s = 1 mm, jitter +-0.25 s) as a ball
// (radius 28.8 s) or as a paint layer on paper (a 100 x 10 x 100 slab). Zhu–Bridson field with
// kernel_radius 2 s and particle_radius 0.5 s on a grid of cell s / 2, then marching tetrahedra.
// BM_surface_field and BM_surface_mesh time the two stages; BM_surface_total is extract_surface().
// Template over the thread count (1 or 2).

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include <tbb/global_control.h>

#include "paintsph/render/surface.hpp"

namespace ps = paintsph;
namespace rd = ps::render;
using ps::real;
using ps::vec3;

namespace {

constexpr real spacing = real(1e-3);

const std::vector<vec3>& particles(int shape) {
  static std::vector<vec3> cache[2];
  auto& x = cache[shape];
  if (!x.empty()) return x;
  std::mt19937 rng(7);
  std::uniform_real_distribution<real> jitter(real(-0.25) * spacing, real(0.25) * spacing);
  if (shape == 0) {
    const real R = real(28.8) * spacing;
    for (int k = -29; k <= 29; ++k)
      for (int j = -29; j <= 29; ++j)
        for (int i = -29; i <= 29; ++i) {
          const vec3 p = spacing * vec3(real(i), real(j), real(k));
          if (p.norm() <= R) x.push_back(p + vec3(jitter(rng), jitter(rng), jitter(rng)));
        }
  } else {
    for (int k = 0; k < 100; ++k)
      for (int j = 0; j < 10; ++j)
        for (int i = 0; i < 100; ++i) x.push_back(spacing * vec3(real(i), real(j), real(k)) + vec3(jitter(rng), jitter(rng), jitter(rng)));
  }
  return x;
}

rd::surface_settings settings() {
  rd::surface_settings st;
  st.cell_size = real(0.5) * spacing;
  st.kernel_radius = 2 * spacing;
  st.particle_radius = real(0.5) * spacing;
  return st;
}

void label(benchmark::State& state, std::size_t n, const rd::triangle_mesh* m) {
  state.counters["particles"] = static_cast<double>(n);
  if (m != nullptr) state.counters["triangles"] = static_cast<double>(m->triangle_count());
  state.counters["ns_per_particle"] = benchmark::Counter(static_cast<double>(n) * static_cast<double>(state.iterations()) * 1e-9,
                                                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(state.range(0) == 0 ? "ball" : "slab");
}

template <int threads>
void BM_surface_field(benchmark::State& state) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
  const auto& x = particles(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    auto phi = rd::zhu_bridson_field({x, {}, {}}, settings());
    benchmark::DoNotOptimize(phi.values().data());
  }
  label(state, x.size(), nullptr);
}

template <int threads>
void BM_surface_mesh(benchmark::State& state) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
  const auto& x = particles(static_cast<int>(state.range(0)));
  const auto phi = rd::zhu_bridson_field({x, {}, {}}, settings());
  rd::triangle_mesh m;
  for (auto _ : state) {
    m = rd::marching_tetrahedra(phi);
    benchmark::DoNotOptimize(m.positions.data());
  }
  label(state, x.size(), &m);
  state.counters["grid_nodes"] = static_cast<double>(phi.node_count());
}

template <int threads>
void BM_surface_total(benchmark::State& state) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
  const auto& x = particles(static_cast<int>(state.range(0)));
  rd::triangle_mesh m;
  for (auto _ : state) {
    m = rd::extract_surface({x, {}, {}}, settings());
    benchmark::DoNotOptimize(m.positions.data());
  }
  label(state, x.size(), &m);
}

}  // namespace

BENCHMARK_TEMPLATE(BM_surface_field, 1)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_surface_field, 2)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_surface_mesh, 1)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_surface_mesh, 2)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_surface_total, 1)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_surface_total, 2)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
