// No allocation in the step (issue 17, item 3): after a few warm-up frames, basic_simulation::advance() makes no
// heap allocation while the particle count does not grow. Each scene turns on a different set of policies, so
// that together they cover every policy of every slot:
//
//   paint on paper   pcisph, implicit viscosity, von_mises, curvature_fick, lucas_washburn, akinci
//   dfsph on paper   dfsph, explicit_laplacian, von_mises, fick, lucas_washburn, akinci; reorder every sub-step
//   wcsph tank       wcsph, explicit_laplacian; remove_outside
//   clavet ink       clavet_relaxation, clavet_impulses, clavet_springs; move_boundaries (a sliding plate)
//   periodic channel pcisph, explicit_laplacian on a domain periodic in x and z (a Couette plate)
//
// Scratch arrays keep their capacity, and one whose size creeps up (more neighbour pairs as a drop spreads, more
// springs) grows its capacity at least twofold (reserve_growing), so such a scene still allocates, rarely: a
// falling Clavet blob allocated twice in 100 frames as it spread on its plate (its fluid -> wall pair lists
// doubled). The scenes here keep their pair counts near the warm-up's: a drop already touching its paper, a tank
// at rest, ink lying on its plate (which the warm-up moves through a whole cell of the grid).
//
// The count is every call of the global operator new, on any thread (counting_new.cpp). oneTBB's own task
// storage does not come from operator new (it uses malloc, or tbbmalloc when that is loaded), so it is not
// counted here.

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstddef>
#include <filesystem>
#include <new>
#include <string>

#include <fmt/format.h>
#include <tbb/global_control.h>
#include <paintsph/paintsph.hpp>
#include "scenes/flower.hpp"
#include "scenes/scenes.hpp"

#include "counting_new.hpp"

namespace {

namespace ps = paintsph;
using ps::real;
using ps::vec3;

constexpr double frame = 1.0 / 60;

// A point or vector from double literals, m (or m/s).
vec3 v3(double x, double y, double z) { return {static_cast<real>(x), static_cast<real>(y), static_cast<real>(z)}; }

struct allocations {
  std::size_t count = 0;  // operator new calls
  std::size_t bytes = 0;  // bytes they asked for
};

// Runs `warmup` frames, then counts the allocations of the next `frames` ones.
template <class Sim>
allocations count_frames(Sim& sim, int warmup, int frames) {
  for (int f = 0; f < warmup; ++f) (void)sim.advance(frame);
  const std::size_t c0 = counting_new::count(), b0 = counting_new::bytes();
  counting_new::arm_trace(true);
  for (int f = 0; f < frames; ++f) (void)sim.advance(frame);
  counting_new::arm_trace(false);
  return {counting_new::count() - c0, counting_new::bytes() - b0};
}

// After `warmup` frames, 100 frames at the default thread count, then 20 on one thread: none may allocate.
template <class Sim>
void check_no_allocation(const std::string& name, Sim& sim, int warmup = 5) {
  const std::size_t n0 = sim.particles().size();
  const allocations a = count_frames(sim, warmup, 100);
  fmt::print("{}: {} -> {} fluid particles, {} boundary; {} allocations ({} bytes) in 100 frames\n", name, n0, sim.particles().size(),
             sim.boundary().size(), a.count, a.bytes);
  CHECK(sim.particles().size() > 0);
  CHECK(a.count == 0);
  CHECK(a.bytes == 0);
  const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const allocations b = count_frames(sim, 2, 20);
  fmt::print("{} (1 thread): {} allocations ({} bytes) in 20 frames\n", name, b.count, b.bytes);
  CHECK(b.count == 0);
}

// Liquid carrying two pigments; elastic (binder) when `elasticity` > 0 (m^2/s^2).
ps::fluid_material paint(real elasticity) {
  ps::fluid_material m;
  m.name = "paint";
  m.kinematic_viscosity = real(1e-4);
  m.elasticity = elasticity;
  m.diffusivity = real(1e-7);
  m.diffusivity_weight = real(1e-9);
  m.concentrations = {real(0.1), real(0.05)};
  return m;
}

// A slowly absorbing sheet: a 1 mm particle soaks in over about a second, so the drop lasts the whole test.
ps::paper_material paper() {
  ps::paper_material p;
  p.capillary_radius = real(1e-7);
  p.porosity = real(0.5);
  p.thickness = real(0.02);
  return p;
}

// A drop of paint of radius 3 mm falling on a 14 mm wide sheet at 1 mm spacing (about 120 fluid and 590 paper
// particles).
template <class P>
typename ps::simulation_builder<P>::simulation_type paint_on_paper(ps::simulation_settings s) {
  const real dx = real(1e-3);
  s.spacing = dx;
  s.max_dt = real(1e-3);
  return ps::simulation_builder<P>{}
      .settings(s)
      .add_paper(paper(), ps::shapes::box(v3(-7 * dx, -3 * dx, -7 * dx), v3(7 * dx, 0, 7 * dx)))
      .add_fluid(paint(real(0.5)), ps::shapes::sphere(v3(0, 4 * dx, 0), 3 * dx), v3(0, real(-0.3), 0))
      .build();
}

}  // namespace

TEST_CASE("the counting operator new counts") {
  // Direct calls: a new-expression whose result does not escape may be elided by the compiler.
  const std::size_t c0 = counting_new::count(), b0 = counting_new::bytes();
  void* p = ::operator new(24);
  ::operator delete (p, std::size_t{24});
  void* q = ::operator new[](40, std::align_val_t{64});
  ::operator delete[](q, std::align_val_t{64});
  CHECK(counting_new::count() - c0 == 2);
  CHECK(counting_new::bytes() - b0 == 64);
}

TEST_CASE("allocation: paint on paper (pcisph, implicit viscosity, von Mises, curvature Fick, Lucas-Washburn, Akinci)") {
  using pol =
      ps::policies<ps::neighbor::uniform_grid, ps::pressure::pcisph, ps::viscosity::implicit, ps::elasticity::von_mises,
                   ps::diffusion::curvature_fick, ps::absorption::lucas_washburn, ps::kernels::cubic_spline, ps::surface_tension::akinci>;
  auto sim = paint_on_paper<pol>({});
  check_no_allocation("paint on paper", sim);
}

TEST_CASE("allocation: dfsph on paper (dfsph, explicit viscosity, von Mises, Fick, Lucas-Washburn, Akinci, reorder)") {
  using pol = ps::policies<ps::neighbor::uniform_grid, ps::pressure::dfsph, ps::viscosity::explicit_laplacian, ps::elasticity::von_mises,
                           ps::diffusion::fick, ps::absorption::lucas_washburn, ps::kernels::cubic_spline, ps::surface_tension::akinci>;
  ps::simulation_settings s;
  s.reorder_interval = 1;
  auto sim = paint_on_paper<pol>(s);
  check_no_allocation("dfsph on paper", sim);
}

TEST_CASE("allocation: wcsph water in an open tank (remove_outside)") {
  using pol = ps::policies<ps::neighbor::uniform_grid, ps::pressure::wcsph, ps::viscosity::explicit_laplacian>;
  const real dx = real(0.01);
  ps::simulation_settings s;
  s.spacing = dx;
  s.remove_outside = true;
  s.domain = ps::aabb{v3(-0.04, -0.04, -0.04), v3(0.1, 0.14, 0.08)};
  ps::fluid_material water;
  water.kinematic_viscosity = real(2e-3);
  auto sim = ps::simulation_builder<pol>{}
                 .settings(s)
                 .add_wall(ps::shapes::container(v3(0, 0, 0), v3(0.06, 0.1, 0.04), 3 * dx))
                 .add_fluid(water, ps::shapes::box(v3(0, 0, 0), v3(0.06, 0.05, 0.04)))
                 .build();
  check_no_allocation("wcsph tank", sim);
}

TEST_CASE("allocation: clavet ink on a moving plate (clavet_relaxation, clavet_impulses, clavet_springs, move_boundaries)") {
  using pol = ps::policies<ps::neighbor::uniform_grid, ps::pressure::clavet_relaxation, ps::viscosity::clavet_impulses,
                           ps::elasticity::clavet_springs>;
  const real dx = real(0.01);
  ps::simulation_settings s;
  s.spacing = dx;
  s.move_boundaries = true;
  s.domain = ps::aabb{v3(-0.2, -0.05, -0.2), v3(0.2, 0.15, 0.2)};
  auto sim = ps::simulation_builder<pol>{}
                 .settings(s)
                 .add_wall(ps::shapes::box(v3(-0.12, -0.03, -0.12), v3(0.12, 0, 0.12)))
                 .add_fluid(ps::fluid_material{}, ps::shapes::box(v3(-0.04, 0, -0.04), v3(0.04, 0.04, 0.04)))
                 .build();
  // The plate slides along x at 1 cm/s and drags the ink with it. How full the fullest cell of the plate's lattice
  // is depends on the lattice's offset from the grid's cells, which the motion changes; the warm-up moves the
  // plate through a whole cell (2 cm) so that the measured frames meet no cell fuller than the warm-up's.
  for (vec3& u : sim.boundary().velocities) u = v3(0.01, 0, 0);
  check_no_allocation("clavet ink", sim, 125);
}

TEST_CASE("allocation: periodic channel (pcisph, explicit viscosity, periodic x and z)") {
  using pol = ps::policies<ps::neighbor::uniform_grid, ps::pressure::pcisph, ps::viscosity::explicit_laplacian>;
  const real dx = real(0.01), l = 8 * dx, lx = 6 * dx;
  ps::simulation_settings s;
  s.spacing = dx;
  s.gravity = vec3::Zero();
  s.periodic = {true, false, true};
  s.domain = ps::aabb{v3(0, -6 * dx, 0), v3(lx, l + 6 * dx, lx)};
  ps::fluid_material m;
  m.kinematic_viscosity = real(1e-3);
  auto sim = ps::simulation_builder<pol>{}
                 .settings(s)
                 .add_fluid(m, ps::shapes::box(v3(0, 0, 0), v3(lx, l, lx)))
                 .add_wall(ps::shapes::box(v3(0, -3 * dx, 0), v3(lx, 0, lx)))
                 .add_wall(ps::shapes::box(v3(0, l, 0), v3(lx, l + 3 * dx, lx)))
                 .build();
  auto& b = sim.boundary();
  for (std::size_t k = 0; k < b.size(); ++k)
    if (b.positions[k].y() > l) b.velocities[k] = v3(0.01, 0, 0);
  check_no_allocation("periodic channel", sim);
}

// Not run by default (hidden tag): the cost of the roll-back copies next to the frame they guard, for the
// 2,000-particle dam break of scenes.hpp. Run: test_allocation "[rollback_cost]".
TEST_CASE("allocation: roll-back copy cost of the dam break", "[.][rollback_cost]") {
  using clock = std::chrono::steady_clock;
  ps::scenes::dam_break scene;
  ps::simulation_builder<> b;
  scene.configure(b);
  auto sim = b.build();
  for (int f = 0; f < 5; ++f) (void)sim.advance(frame);
  const auto a0 = clock::now();
  const std::size_t c0 = counting_new::count();
  std::size_t substeps = 0;
  constexpr int frames = 20;
  counting_new::arm_trace(true);
  for (int f = 0; f < frames; ++f) substeps += sim.advance(frame).substeps;
  counting_new::arm_trace(false);
  const std::size_t frame_allocations = counting_new::count() - c0;
  const double frame_s = std::chrono::duration<double>(clock::now() - a0).count() / frames;
  // What advance() copies at the start of every call, into storage kept from the call before.
  ps::particle_set fluid_copy = sim.particles();
  ps::boundary_set boundary_copy = sim.boundary();
  constexpr int copies = 2000;
  const std::size_t c1 = counting_new::count();
  const auto t0 = clock::now();
  for (int k = 0; k < copies; ++k) {
    fluid_copy = sim.particles();
    boundary_copy = sim.boundary();
  }
  const double copy_s = std::chrono::duration<double>(clock::now() - t0).count() / copies;
  const std::size_t copy_allocations = counting_new::count() - c1;
  const auto t1 = clock::now();
  for (int k = 0; k < copies; ++k) {
    std::copy(sim.particles().positions().begin(), sim.particles().positions().end(), fluid_copy.positions().begin());
    std::copy(sim.particles().velocities().begin(), sim.particles().velocities().end(), fluid_copy.velocities().begin());
  }
  const double xv_s = std::chrono::duration<double>(clock::now() - t1).count() / copies;
  fmt::print(
      "dam break: {} fluid, {} boundary particles; advance(1/60): {:.3f} ms ({:.1f} sub-steps, {} allocations per frame); "
      "fluid + boundary copy: {:.2f} us ({:.3f}% of a frame, {} allocations); positions + velocities only: {:.2f} us\n",
      sim.particles().size(), sim.boundary().size(), frame_s * 1e3, static_cast<double>(substeps) / frames,
      static_cast<double>(frame_allocations) / frames, copy_s * 1e6, 100 * copy_s / frame_s, copy_allocations, xv_s * 1e6);
  CHECK(copy_allocations == 0);
}

TEST_CASE("allocation: checkpoint and policy roll-back cost of the flower", "[.][rollback_cost]") {
  using clock = std::chrono::steady_clock;
  ps::scenes::flower scene;
  scene.mask = std::filesystem::path(__FILE__).parent_path() / "../../examples/flower/flower_mask.png";
  ps::simulation_builder<ps::scenes::flower::policies_type> b;
  scene.configure(b);
  auto sim = b.build();
  for (int f = 0; f < 3; ++f) (void)sim.advance(frame);
  const auto a0 = clock::now();
  constexpr int frames = 5;
  for (int f = 0; f < frames; ++f) (void)sim.advance(frame);
  const double frame_s = std::chrono::duration<double>(clock::now() - a0).count() / frames;
  std::vector<std::byte> buffer;
  sim.save_state(buffer);
  constexpr int saves = 50;
  const auto t0 = clock::now();
  for (int k = 0; k < saves; ++k) {
    buffer.clear();
    sim.save_state(buffer);
  }
  const double save_s = std::chrono::duration<double>(clock::now() - t0).count() / saves;
  fmt::print("flower: {} fluid, {} boundary particles; advance(1/60): {:.3f} ms; save_state: {} bytes in {:.1f} us ({:.2f}% of a frame)\n",
             sim.particles().size(), sim.boundary().size(), frame_s * 1e3, buffer.size(), save_s * 1e6, 100 * save_s / frame_s);
  CHECK(buffer.size() > 0);
}
