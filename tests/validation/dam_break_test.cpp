#include <catch2/catch.hpp>

#include <cmath>

#include <fmt/format.h>

#include "paintsph/scenes/scenes.hpp"

namespace ps = paintsph;
using ps::real;

TEST_CASE("dam break front against Martin and Moyce", "[validation][pcisph]") {
  ps::scenes::dam_break scene;
  ps::simulation_builder<> b;
  scene.configure(b);
  auto sim = b.build();
  const double a = static_cast<double>(scene.a);
  const auto tank = scene.tank();
  std::size_t crossed = 0, flagged = 0, outside = 0;
  double worst = 0;
  fmt::print("dam break ({} particles, a = {} m, spacing {} m):\n     T   Z(ref)  Z(sim)  deviation\n", sim.particles().size(), a,
             scene.spacing);
  // Front error: the scene's comparison (shared with bench/sweeps); the crossings are checked per row here.
  const auto fe = scene.compare_martin_moyce(sim, [&](double T, double Z, double dev, const ps::step_report& r) {
    flagged += r.non_finite_state || r.particles_left_domain ? 1 : 0;
    for (const auto& x : sim.particles().positions()) {
      if (!tank.contains(x)) {
        const ps::vec3 out = (tank.lo - x).cwiseMax(x - tank.hi).cwiseMax(ps::vec3::Zero());
        worst = std::max(worst, static_cast<double>(out.maxCoeff()));
        ++outside;
      }
      crossed += tank.inflated(scene.spacing / 2).contains(x) ? 0 : 1;
    }
    fmt::print("  {:5.3f}  {:6.3f}  {:6.3f}  {:+6.1f}%\n", T, Z, Z * (1 + dev), 100 * dev);
  });
  const double max_dev = fe.max_abs;
  fmt::print(
      "dam break: mean |deviation| {:.1f}%, max {:.1f}%; particle centres past the inner wall face {} times, "
      "at most {:.2f} spacings (past the first wall layer: {})\n",
      100 * fe.mean_abs, 100 * max_dev, outside, worst / static_cast<double>(scene.spacing), crossed);
  CHECK(flagged == 0);
  // A crossing is a particle centre past the centre of the first wall layer (half a spacing beyond the wall face).
  CHECK(crossed == 0);
  // Simulated fronts run ahead of the experiment (no gate, no wall friction); the bound is what this
  // resolution (10 particles across a) meets with margin.
  CHECK(fe.mean_abs < 0.15);
  CHECK(max_dev < 0.25);
}
