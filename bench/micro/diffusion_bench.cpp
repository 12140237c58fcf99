// Pigment-diffusion microbenchmarks: the cost of diffusion per flow sub-step (one apply() with one
// sub-cycle: pair coefficients + one explicit update) for K = 1, 3 and 8 pigments, and of one extra
// sub-cycle alone (what sub-cycling adds per cycle).
//
// Input: 47^3 = 103,823 particles on a lattice of spacing s = 1 mm jittered by +-0.25 s (fixed seed), support
// h = 2 s, about 33 neighbours each, in lattice (spatially coherent) order; the same neighbour lists, densities
// and step_context the simulation hands the policy (shared/cases/diffusion_fixture.hpp).
// Each benchmark is a template over the thread count (1 or 2, tbb::global_control).
// Counters: ns_per_particle and ns_per_pair (wall time per neighbour pair of the CSR lists).

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <type_traits>
#include <vector>

#include <tbb/global_control.h>

#include "cases/diffusion_fixture.hpp"
#include "paintsph/diffusion/curvature_fick.hpp"
#include "paintsph/diffusion/fick.hpp"
#include "paintsph/diffusion/pairwise.hpp"

using paintsph_test::diffusion_cloud;
namespace ps = paintsph;
using ps::real;

namespace {

std::unique_ptr<diffusion_cloud> make_cloud(int n, std::size_t pigments) {
  auto cl = std::make_unique<diffusion_cloud>(real(1e-3), pigments);
  ps::fluid_material m;
  m.diffusivity = real(1e-6);         // m^2/s: sub-cycle limit ~0.1 s^2/D = 0.1 s, so one sub-cycle per call below
  m.diffusivity_weight = real(1e-9);  // m^3/s
  cl->add_material(m);
  cl->fill(n, n, n, real(0.25), 42, [](const ps::vec3&) { return std::uint16_t{0}; });
  cl->refresh();
  for (std::size_t i = 0; i < cl->fluid.size(); ++i) {
    const auto c = cl->fluid.concentration(i);
    const auto& p = cl->fluid.positions()[i];
    for (std::size_t q = 0; q < c.size(); ++q) c[q] = real(0.5) + real(0.5) * std::sin(real(200) * p.x() + real(q));
  }
  return cl;
}

void counters(benchmark::State& state, const diffusion_cloud& cl) {
  const double iters = static_cast<double>(state.iterations());
  state.counters["ns_per_particle"] =
      benchmark::Counter(iters * static_cast<double>(cl.fluid.size()) * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["ns_per_pair"] = benchmark::Counter(iters * static_cast<double>(cl.fluid_neighbors.pairs()) * 1e-9,
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["particles"] = static_cast<double>(cl.fluid.size());
  state.counters["pairs"] = static_cast<double>(cl.fluid_neighbors.pairs());
  state.SetComplexityN(static_cast<benchmark::IterationCount>(cl.fluid.size()));
}

// One flow sub-step of diffusion: apply() with ctx.dt under the sub-cycle limit.
template <class Policy, int Threads>
void BM_diffusion_substep(benchmark::State& state) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, Threads);
  auto cl = make_cloud(static_cast<int>(state.range(1)), static_cast<std::size_t>(state.range(0)));
  Policy p;
  if constexpr (std::is_same_v<Policy, ps::diffusion::curvature_fick>) p.settings.max_diffusivity = real(1e-6);
  for (auto _ : state) {
    auto ctx = cl->context(real(1e-3));
    p.apply(ctx);
    benchmark::DoNotOptimize(cl->fluid.concentrations().data());
  }
  if (p.last_subcycles() != 1) state.SkipWithError("expected one sub-cycle per apply()");
  counters(state, *cl);
}

// One extra sub-cycle of fick: the explicit update alone, coefficients cached.
template <int Threads>
void BM_fick_subcycle(benchmark::State& state) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, Threads);
  auto cl = make_cloud(static_cast<int>(state.range(1)), static_cast<std::size_t>(state.range(0)));
  auto ctx = cl->context(real(1e-3));
  std::vector<real> coef;
  ps::diffusion::pair_scratch scratch;
  ps::diffusion::build_pair_coefficients(ctx, coef, true, scratch);
  for (real& a : coef) a *= real(1e-6);
  const auto c = cl->fluid.concentrations();
  std::vector<real> dst(c.size());
  const std::size_t k = cl->fluid.pigment_count();
  for (auto _ : state) {
    ps::diffusion::euler_step(cl->fluid_neighbors, coef, c, dst, k, real(1e-3));
    benchmark::DoNotOptimize(dst.data());
  }
  counters(state, *cl);
}

void pigment_args(benchmark::internal::Benchmark* b) {
  for (const int k : {1, 3, 8}) b->Args({k, 47});
  b->ArgNames({"K", "n"})->Unit(benchmark::kMillisecond)->UseRealTime();
}
void size_args(benchmark::internal::Benchmark* b) {
  for (const int n : {22, 30, 38, 47}) b->Args({1, n});
  b->ArgNames({"K", "n"})->Unit(benchmark::kMillisecond)->UseRealTime()->Complexity(benchmark::oN);
}

}  // namespace

BENCHMARK_TEMPLATE(BM_diffusion_substep, ps::diffusion::fick, 1)->Apply(pigment_args);
BENCHMARK_TEMPLATE(BM_diffusion_substep, ps::diffusion::fick, 2)->Apply(pigment_args);
BENCHMARK_TEMPLATE(BM_diffusion_substep, ps::diffusion::curvature_fick, 1)->Apply(pigment_args);
BENCHMARK_TEMPLATE(BM_diffusion_substep, ps::diffusion::curvature_fick, 2)->Apply(pigment_args);
BENCHMARK_TEMPLATE(BM_fick_subcycle, 1)->Apply(pigment_args);
BENCHMARK_TEMPLATE(BM_fick_subcycle, 2)->Apply(pigment_args);
BENCHMARK_TEMPLATE(BM_diffusion_substep, ps::diffusion::fick, 2)->Name("BM_fick_substep_over_N/threads:2")->Apply(size_args);
