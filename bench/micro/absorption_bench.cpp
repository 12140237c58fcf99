// Cost of one absorption::lucas_washburn sub-step (apply()) at scale: 100k liquid particles standing on a
// 50k-particle sheet of paper.
//
// Scene: a side x side lattice (side = 158 for the headline case) (spacing 1 mm), paper 2 layers deep (49,928 particles), liquid 4 layers
// above it (99,856 particles; the bottom layer, 24,964 particles, is in contact). Jittered by +-0.1 s. The fluid -> boundary lists are
// built once (the simulation builds them anyway). dt = 1e-8 s keeps every particle below its absorption threshold, so each iteration does
// the same work: contact search, Washburn update of every contact, and (deposit = 1) the serial transfer of pigment onto the paper
// particles and the map for every contact. deposit = 0 sets deposition_rate = 0 and shows what the
// parallel part alone costs.
// Counters: s_per_liquid (wall time per liquid particle, printed with an SI prefix: 60n = 60 ns), contacts.

#include <benchmark/benchmark.h>

#include <cstdint>
#include <map>
#include <memory>
#include <random>
#include <vector>

#include <tbb/global_control.h>

#include "paintsph/absorption/lucas_washburn.hpp"
#include "paintsph/core/kernels.hpp"

namespace ps = paintsph;
using ps::real;
using ps::vec3;

namespace {

constexpr real spacing = real(1e-3);

struct absorption_scene {
  ps::particle_set fluid{2};
  ps::boundary_set boundary;
  ps::neighbor::neighbor_lists ff, fb;
  std::vector<ps::fluid_material> materials;
  std::vector<ps::paper_material> papers;
  std::vector<vec3> accel;
  std::vector<std::uint8_t> remove;
  ps::step_report report;
  ps::kernels::cubic_spline kernel{2 * spacing};

  explicit absorption_scene(int side) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<real> j(real(-0.1) * spacing, real(0.1) * spacing);
    boundary.pigment_count = 2;
    for (int y = 0; y < 2; ++y)
      for (int z = 0; z < side; ++z)
        for (int x = 0; x < side; ++x)
          boundary.add(vec3((real(x) + real(0.5)) * spacing, -(real(y) + real(0.5)) * spacing, (real(z) + real(0.5)) * spacing),
                       ps::boundary_kind::paper, 0);
    for (real& v : boundary.volumes) v = spacing * spacing * spacing;
    const real mass = 1000 * spacing * spacing * spacing;
    for (int y = 0; y < 4; ++y)
      for (int z = 0; z < side; ++z)
        for (int x = 0; x < side; ++x) {
          const std::size_t i = fluid.add(vec3((real(x) + real(0.5)) * spacing + j(rng), (real(y) + real(0.5)) * spacing + j(rng),
                                               (real(z) + real(0.5)) * spacing + j(rng)),
                                          mass, 0);
          fluid.concentration(i)[0] = real(0.1);
          fluid.concentration(i)[1] = real(0.05);
          fluid.pressures()[i] = real(30);
        }
    ps::fluid_material water;
    materials.push_back(water);
    ps::paper_material paper;
    paper.capillary_radius = real(1e-5);
    paper.thickness = real(0.02);
    papers.push_back(paper);
    const ps::aabb domain{vec3(-4 * spacing, -4 * spacing, -4 * spacing),
                          vec3(real(side + 4) * spacing, 8 * spacing, real(side + 4) * spacing)};
    ps::neighbor::uniform_grid grid;
    grid.index(boundary.positions, kernel.support(), domain);
    grid.build_query_lists(fluid.positions(), fb);
    ff.offsets.assign(fluid.size() + 1, 0);
    accel.assign(fluid.size(), vec3::Zero());
    remove.assign(fluid.size(), 0);
  }

  ps::step_context<ps::kernels::cubic_spline> context() {
    return {fluid, boundary, ff, fb, materials, papers, kernel, accel, remove, real(1e-8), spacing, 0, vec3(0, real(-9.81), 0), report};
  }
};

absorption_scene& shared_scene(int side) {
  static std::map<int, std::unique_ptr<absorption_scene>> scenes;
  auto& s = scenes[side];
  if (!s) s = std::make_unique<absorption_scene>(side);
  return *s;
}

void BM_absorption_substep(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(state.range(0)));
  auto& s = shared_scene(static_cast<int>(state.range(2)));
  ps::absorption::lucas_washburn policy;
  policy.settings.deposition_rate = state.range(1) != 0 ? real(1) : real(0);
  auto ctx = s.context();
  for (auto _ : state) {
    std::fill(s.remove.begin(), s.remove.end(), std::uint8_t{0});
    policy.apply(ctx);
    benchmark::DoNotOptimize(s.fluid.penetrations().data());
  }
  state.counters["s_per_liquid"] = benchmark::Counter(static_cast<double>(s.fluid.size()) * static_cast<double>(state.iterations()),
                                                      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["contacts"] = static_cast<double>(policy.statistics().contacts);
  state.counters["liquid"] = static_cast<double>(s.fluid.size());
  state.counters["paper"] = static_cast<double>(s.boundary.size());
  state.SetComplexityN(static_cast<std::int64_t>(s.fluid.size()));
}

}  // namespace

// The 100k-on-50k case, both thread counts, deposition off and on.
BENCHMARK(BM_absorption_substep)
    ->ArgNames({"threads", "deposit", "side"})
    ->ArgsProduct({{1, 2}, {0, 1}, {158}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// Scaling over N (4 * side^2 liquid particles), one thread, deposition on.
BENCHMARK(BM_absorption_substep)
    ->Name("BM_absorption_scaling")
    ->ArgNames({"threads", "deposit", "side"})
    ->ArgsProduct({{1}, {1}, {40, 80, 158}})
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oN);
