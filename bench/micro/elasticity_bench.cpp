// Cost of the viscoelastic force policies: one sub-step of elasticity::von_mises (and its three stages),
// explicit and implicit viscosity at 100k particles; whole sub-steps of a scene with elasticity::none
// against von_mises (the none policy must cost nothing); simulated seconds per wall second of the Pollock
// blob with explicit against implicit viscosity.
#include <cstdlib>
#include <memory>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <paintsph/paintsph.hpp>
#include <paintsph/testing/policy_harness.hpp>

#include "scenes/scenes.hpp"

namespace ps = paintsph;
using ps::real;
using ps::vec3;

namespace {

// PAINTSPH_BENCH_THREADS=n limits oneTBB to n threads for the whole program: with n = 1 the CPU time column
// is the whole cost (Google Benchmark's CPU time counts the calling thread only).
const std::unique_ptr<tbb::global_control> thread_limit = [] {
  const char* e = std::getenv("PAINTSPH_BENCH_THREADS");
  const int n = e ? std::atoi(e) : 0;
  return n > 0 ? std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(n)) : nullptr;
}();

// A jittered block of about n binder particles over a plate, with lists and densities (testing::policy_harness),
// and a shear flow.
struct bench_scene : ps::testing::policy_harness<> {
  real s = real(0.01);

  explicit bench_scene(std::size_t n) : policy_harness(real(0.01)) {
    add_material(ps::scenes::pollock_binder());
    const int side = static_cast<int>(std::cbrt(static_cast<double>(n)));
    std::mt19937 rng(1);
    std::uniform_real_distribution<real> u(-real(0.1) * s, real(0.1) * s);
    for (int k = 0; k < side; ++k)
      for (int j = 0; j < side; ++j)
        for (int i = 0; i < side; ++i) {
          const vec3 p = (vec3(real(i), real(j), real(k)) + vec3::Constant(real(0.5))) * s + vec3(u(rng), u(rng), u(rng));
          add_fluid(p, 0, vec3(real(0.5) * p.y(), 0, real(-0.2) * p.x()));
        }
    for (int k = -2; k < side + 2; ++k)
      for (int j = -3; j < 0; ++j)
        for (int i = -2; i < side + 2; ++i) add_boundary((vec3(real(i), real(j), real(k)) + vec3::Constant(real(0.5))) * s);
    refresh();
  }
};

bench_scene& scene(std::size_t n) {
  static std::size_t last = 0;
  static std::unique_ptr<bench_scene> sc;
  if (!sc || last != n) {
    sc = std::make_unique<bench_scene>(n);
    last = n;
  }
  return *sc;
}

void set_pairs(benchmark::State& st, const bench_scene& sc) {
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()) * static_cast<std::int64_t>(sc.fluid_neighbors.pairs()));
  st.counters["particles"] = static_cast<double>(sc.fluid.size());
  st.counters["pairs_per_particle"] = static_cast<double>(sc.fluid_neighbors.pairs()) / static_cast<double>(sc.fluid.size());
}

void BM_elasticity_substep(benchmark::State& st) {
  auto& sc = scene(static_cast<std::size_t>(st.range(0)));
  ps::elasticity::von_mises vm;
  for (auto _ : st) {
    auto ctx = sc.context(real(1e-4));
    vm.apply(ctx);
    benchmark::ClobberMemory();
  }
  set_pairs(st, sc);
  st.SetComplexityN(st.range(0));
}
BENCHMARK(BM_elasticity_substep)->Arg(25000)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime()->Complexity(benchmark::oN);

void BM_elasticity_gradient(benchmark::State& st) {
  auto& sc = scene(100000);
  ps::elasticity::von_mises vm;
  vm.settings.gradient_correction = st.range(0) != 0;
  for (auto _ : st) {
    auto ctx = sc.context(real(1e-4));
    vm.compute_velocity_gradients(ctx);
    benchmark::ClobberMemory();
  }
  set_pairs(st, sc);
  st.SetLabel(st.range(0) ? "corrected" : "uncorrected");
}
BENCHMARK(BM_elasticity_gradient)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_elasticity_force(benchmark::State& st) {
  auto& sc = scene(100000);
  ps::elasticity::von_mises vm;
  {
    auto ctx = sc.context(real(1e-4));
    vm.apply(ctx);
  }
  for (auto _ : st) {
    auto ctx = sc.context(real(1e-4));
    vm.add_accelerations(ctx);
    benchmark::ClobberMemory();
  }
  set_pairs(st, sc);
}
BENCHMARK(BM_elasticity_force)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_viscosity_explicit(benchmark::State& st) {
  auto& sc = scene(100000);
  ps::viscosity::explicit_laplacian vis;
  for (auto _ : st) {
    auto ctx = sc.context(real(1e-4));
    vis.apply(ctx);
    benchmark::ClobberMemory();
  }
  set_pairs(st, sc);
}
BENCHMARK(BM_viscosity_explicit)->Unit(benchmark::kMillisecond)->UseRealTime();

// Implicit viscosity on the Pollock viscosity at dt = k x the explicit viscous limit (warm-started
// from the previous sub-step, as in a run).
void BM_viscosity_implicit(benchmark::State& st) {
  auto& sc = scene(100000);
  ps::viscosity::implicit vis;
  const real h = sc.kernel.support();
  const real dt = static_cast<real>(st.range(0)) * real(0.125) * h * h / sc.materials[0].kinematic_viscosity;
  std::size_t iters = 0, solves = 0;
  for (auto _ : st) {
    auto ctx = sc.context(dt);
    std::fill(sc.acceleration.begin(), sc.acceleration.end(), vec3::Zero());
    vis.apply(ctx);
    iters += vis.last_solve().iterations;
    ++solves;
    benchmark::ClobberMemory();
  }
  set_pairs(st, sc);
  st.counters["cg_iterations"] = static_cast<double>(iters) / static_cast<double>(solves);
  st.SetLabel("dt = " + std::to_string(st.range(0)) + " x viscous limit");
}
BENCHMARK(BM_viscosity_implicit)->Arg(1)->Arg(10)->Unit(benchmark::kMillisecond)->UseRealTime();

// Whole sub-steps of a solvent block (no binder) with elasticity::none and with von_mises, and of a binder block.
template <class Elasticity>
void BM_step(benchmark::State& st) {
  using pol = ps::policies<ps::neighbor::uniform_grid, ps::pressure::pcisph, ps::viscosity::explicit_laplacian, Elasticity>;
  ps::simulation_settings ss;
  ss.spacing = real(0.01);
  ss.fixed_dt = real(2e-4);
  ps::fluid_material m = st.range(0) ? ps::scenes::pollock_binder() : ps::fluid_material{};
  auto sim = ps::simulation_builder<pol>{}
                 .settings(ss)
                 .add_fluid(m, ps::shapes::box(vec3(0, 0, 0), vec3(real(0.3), real(0.3), real(0.3))))
                 .add_wall(ps::shapes::container(vec3(0, 0, 0), vec3(real(0.3), real(0.4), real(0.3)), real(0.03)))
                 .build();
  for (auto _ : st) {
    const auto r = sim.advance(real(2e-4));
    benchmark::DoNotOptimize(r);
  }
  st.counters["particles"] = static_cast<double>(sim.particles().size());
  st.SetLabel(st.range(0) ? "binder" : "solvent");
}
BENCHMARK_TEMPLATE(BM_step, ps::elasticity::none)->Arg(0)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_TEMPLATE(BM_step, ps::elasticity::von_mises)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// Simulated seconds per wall second: the Pollock blob on a plate, adaptive sub-steps, one 0.02 s frame
// per iteration (a fresh scene each time, so both start from the same state).
template <class Viscosity>
void BM_pollock(benchmark::State& st) {
  using pol = ps::policies<ps::neighbor::uniform_grid, ps::pressure::pcisph, Viscosity, ps::elasticity::von_mises>;
  const real s = real(0.005), r = real(0.04);
  ps::simulation_settings ss;
  ss.spacing = s;
  ss.max_dt = real(0.004);
  double simulated = 0;
  std::size_t substeps = 0, n = 0;
  for (auto _ : st) {
    st.PauseTiming();
    auto sim = ps::simulation_builder<pol>{}
                   .settings(ss)
                   .add_fluid(ps::scenes::pollock_binder(), ps::shapes::sphere(vec3(0, r + real(0.01), 0), r))
                   .add_wall(ps::shapes::box(vec3(-real(0.12), -3 * s, -real(0.12)), vec3(real(0.12), 0, real(0.12))))
                   .build();
    n = sim.particles().size();
    st.ResumeTiming();
    for (int f = 0; f < 5; ++f) {
      const auto rep = sim.advance(real(0.02));
      substeps += rep.substeps;
    }
    simulated += static_cast<double>(sim.time());
  }
  st.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  st.counters["substeps_per_frame"] = static_cast<double>(substeps) / (5.0 * static_cast<double>(st.iterations()));
  st.counters["particles"] = static_cast<double>(n);
}
BENCHMARK_TEMPLATE(BM_pollock, ps::viscosity::explicit_laplacian)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);
BENCHMARK_TEMPLATE(BM_pollock, ps::viscosity::implicit)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace
