#include <catch2/catch.hpp>

#include <string>

#include <fmt/format.h>
#include <tbb/global_control.h>

#include "scenes/scenes.hpp"

namespace ps = paintsph;
using ps::real;

namespace {
bool state_finite(const ps::particle_set& p) {
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!ps::all_finite(p.positions()[i]) || !ps::all_finite(p.velocities()[i])) return false;
  return true;
}
}  // namespace

TEST_CASE("stability: fixed time steps far above the CFL limit fail detectably", "[stability]") {
  ps::scenes::dam_break scene;
  // CFL at the largest dam-break speed (about sqrt(2 g 2a) = 2 m/s): cfl * h / v = 0.2 * 0.02 / 2 = 2 ms.
  const real cfl_dt = real(0.002);
  for (const real k : {real(8), real(16), real(32)}) {
    ps::simulation_builder<> b;
    ps::simulation_settings s;
    s.fixed_dt = k * cfl_dt;
    b.settings(s);
    scene.configure(b);
    auto sim = b.build();
    const auto before = sim.particles().positions();
    const std::vector<ps::vec3> start(before.begin(), before.end());
    bool flagged = false;
    std::string which;
    for (int f = 0; f < 10 && !flagged; ++f) {
      const auto r = sim.advance(real(0.05));
      flagged = r.any_flag();
      if (r.non_finite_state) which += " non_finite_state";
      if (r.pressure_not_converged) which += " pressure_not_converged";
      if (r.particles_left_domain) which += " particles_left_domain";
      // Whatever happened, no NaN or infinity reaches the user.
      REQUIRE(state_finite(sim.particles()));
      if (r.non_finite_state) CHECK(r.simulated == 0);
    }
    fmt::print("stability: fixed dt = {} x CFL ({} s): {}\n", k, s.fixed_dt, flagged ? "flagged" + which : "not flagged");
    CHECK(flagged);
  }
}

TEST_CASE("stability: the adaptive step runs the dam break without a flag", "[stability]") {
  ps::scenes::dam_break scene;
  ps::simulation_builder<> b;
  scene.configure(b);
  auto sim = b.build();
  std::size_t substeps = 0;
  for (int f = 0; f < 12; ++f) {
    const auto r = sim.advance(real(1.0 / 30));
    INFO("frame " << f);
    CHECK_FALSE(r.non_finite_state);
    CHECK_FALSE(r.pressure_not_converged);
    CHECK_FALSE(r.particles_left_domain);
    CHECK_FALSE(r.dt_at_minimum);
    substeps += r.substeps;
  }
  fmt::print("stability: adaptive dam break, 0.4 s in {} sub-steps\n", substeps);
}

TEST_CASE("determinism: 100 sub-steps are bitwise identical with 1 and 2 threads", "[determinism][threads]") {
  auto run = [](int threads) {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    ps::scenes::dam_break scene;
    scene.spacing = real(0.0125);
    ps::simulation_builder<> b;
    ps::simulation_settings s;
    s.fixed_dt = real(0.001);
    s.reorder_interval = 10;
    b.settings(s);
    scene.configure(b).jitter(real(0.1), 3);
    auto sim = b.build();
    sim.advance(real(0.1));
    const auto& p = sim.particles();
    return std::make_tuple(std::vector<ps::vec3>(p.positions().begin(), p.positions().end()),
                           std::vector<ps::vec3>(p.velocities().begin(), p.velocities().end()),
                           std::vector<real>(p.pressures().begin(), p.pressures().end()),
                           std::vector<ps::particle_id>(p.ids().begin(), p.ids().end()));
  };
  const auto one = run(1), two = run(2);
  CHECK(std::get<3>(one) == std::get<3>(two));
  CHECK(std::get<0>(one) == std::get<0>(two));
  CHECK(std::get<1>(one) == std::get<1>(two));
  CHECK(std::get<2>(one) == std::get<2>(two));
}
