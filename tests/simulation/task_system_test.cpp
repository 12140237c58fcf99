// A scheduler the host supplies (issue 17, item 4): the same scene gives the same state, bit for bit, with oneTBB
// at 1 and 2 threads, with the serial task system and with a host's pool on std::thread, for every policy the
// library ships. Tagged [threads]: the ThreadSanitizer pass of scripts/test.sh runs these.
#include <catch2/catch.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

#include <tbb/global_control.h>

#include "simulation_test_util.hpp"
#include "thread_pool_tasks.hpp"

namespace ps = paintsph;

namespace {
constexpr double frame = 1.0 / 60;

struct outcome {
  std::uint64_t hash = 0;
  std::vector<std::byte> state;
};

// Builds the scene with `tasks` current (null: the default, oneTBB), runs `frames` frames with it set on the
// simulation, and returns the state.
template <class Make>
outcome run(Make make, ps::task_system* tasks, int frames) {
  const ps::task_scope scope(tasks);
  auto sim = make();
  sim.set_task_system(tasks);
  for (int f = 0; f < frames; ++f) (void)sim.advance(frame);
  return {ps::state_hash(sim), sim.save_state()};
}

template <class Make>
void check_every_task_system(Make make, int frames) {
  outcome one, two;
  {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = run(make, nullptr, frames);
  }
  {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    two = run(make, nullptr, frames);
  }
  const outcome serial = run(make, &ps::serial_task_system(), frames);
  test_support::thread_pool_tasks pool(2);
  const outcome pooled = run(make, &pool, frames);
  CHECK(two.hash == one.hash);
  CHECK(serial.hash == one.hash);
  CHECK(pooled.hash == one.hash);
  CHECK(serial.state == one.state);
  CHECK(pooled.state == one.state);
  CHECK(two.state == one.state);
}
}  // namespace

TEST_CASE("task systems: every policy gives the same bits with oneTBB at 1 and 2 threads, serial and a host pool",
          "[simulation][task_system][threads]") {
  SECTION("default bundle: uniform grid, pcisph, explicit viscosity") { check_every_task_system(simulation_test::hydrostatic_column, 3); }
  SECTION("pcisph, implicit viscosity, von Mises, curvature Fick, Lucas-Washburn, Akinci surface tension") {
    using pol =
        ps::policies<ps::neighbor::uniform_grid, ps::pressure::pcisph, ps::viscosity::implicit, ps::elasticity::von_mises,
                     ps::diffusion::curvature_fick, ps::absorption::lucas_washburn, ps::kernels::cubic_spline, ps::surface_tension::akinci>;
    check_every_task_system(simulation_test::paint_on_paper<pol>, 4);
  }
  SECTION("dfsph, Fick, Lucas-Washburn") {
    using pol = ps::policies<ps::neighbor::uniform_grid, ps::pressure::dfsph, ps::viscosity::explicit_laplacian, ps::elasticity::von_mises,
                             ps::diffusion::fick, ps::absorption::lucas_washburn>;
    check_every_task_system(simulation_test::paint_on_paper<pol>, 4);
  }
  SECTION("wcsph") {
    using pol = ps::policies<ps::neighbor::uniform_grid, ps::pressure::wcsph>;
    check_every_task_system(simulation_test::paint_on_paper<pol>, 2);
  }
  SECTION("Clavet ink: double density relaxation, impulses, springs") { check_every_task_system(simulation_test::ink, 6); }
}

TEST_CASE("task systems: the builder hands its task system to the simulation", "[simulation][task_system][threads]") {
  test_support::thread_pool_tasks pool(1);
  ps::scenes::hydrostatic_column scene;
  ps::simulation_builder<> b;
  scene.configure(b);
  auto sim = b.tasks(pool).build();
  CHECK(sim.tasks() == &pool);
  auto reference = simulation_test::hydrostatic_column();
  CHECK(sim.tasks() != reference.tasks());
  (void)sim.advance(frame);
  (void)reference.advance(frame);
  CHECK(ps::state_hash(sim) == ps::state_hash(reference));
}
