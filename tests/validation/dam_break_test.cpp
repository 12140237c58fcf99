#include <catch2/catch.hpp>

#include <array>
#include <cmath>

#include <fmt/format.h>

#include "paintsph/scenes/scenes.hpp"

namespace ps = paintsph;
using ps::real;

namespace {
// Martin & Moyce (1952), n^2 = 2: dimensionless time T = t sqrt(2 g / a) and front Z = z / a.
constexpr std::array<std::array<double, 2>, 9> martin_moyce{{{0.832, 1.217},
                                                             {1.219, 1.474},
                                                             {1.997, 2.292},
                                                             {2.547, 2.995},
                                                             {3.345, 4.134},
                                                             {4.034, 4.944},
                                                             {4.418, 5.881},
                                                             {5.091, 6.980},
                                                             {5.685, 7.945}}};
}  // namespace

TEST_CASE("dam break front against Martin and Moyce", "[validation][pcisph]") {
  ps::scenes::dam_break scene;
  ps::simulation_builder<> b;
  scene.configure(b);
  auto sim = b.build();
  const double a = static_cast<double>(scene.a), tscale = std::sqrt(2 * 9.81 / a);
  const auto tank = scene.tank();
  double max_dev = 0, sum_dev = 0;
  std::size_t crossed = 0, flagged = 0, outside = 0;
  double worst = 0;
  fmt::print("dam break ({} particles, a = {} m, spacing {} m):\n     T   Z(ref)  Z(sim)  deviation\n", sim.particles().size(), a,
             scene.spacing);
  for (const auto& [T, Z] : martin_moyce) {
    const real t_target = static_cast<real>(T / tscale);
    const auto r = sim.advance(t_target - sim.time());
    flagged += r.non_finite_state || r.particles_left_domain ? 1 : 0;
    for (const auto& x : sim.particles().positions()) {
      if (!tank.contains(x)) {
        const ps::vec3 out = (tank.lo - x).cwiseMax(x - tank.hi).cwiseMax(ps::vec3::Zero());
        worst = std::max(worst, static_cast<double>(out.maxCoeff()));
        ++outside;
      }
      crossed += tank.inflated(scene.spacing / 2).contains(x) ? 0 : 1;
    }
    const double z = static_cast<double>(scene.front(sim.particles())) / a;
    const double dev = (z - Z) / Z;
    max_dev = std::max(max_dev, std::abs(dev));
    sum_dev += std::abs(dev);
    fmt::print("  {:5.3f}  {:6.3f}  {:6.3f}  {:+6.1f}%\n", T, Z, z, 100 * dev);
  }
  fmt::print(
      "dam break: mean |deviation| {:.1f}%, max {:.1f}%; particle centres past the inner wall face {} times, "
      "at most {:.2f} spacings (past the first wall layer: {})\n",
      100 * sum_dev / martin_moyce.size(), 100 * max_dev, outside, worst / static_cast<double>(scene.spacing), crossed);
  CHECK(flagged == 0);
  // A crossing is a particle centre past the centre of the first wall layer (half a spacing beyond the wall face).
  CHECK(crossed == 0);
  // Simulated fronts run ahead of the experiment (no gate, no wall friction); the bound is what this
  // resolution (10 particles across a) meets with margin.
  CHECK(sum_dev / martin_moyce.size() < 0.15);
  CHECK(max_dev < 0.25);
}
