// Frames of any length (issue 15, item 5): advance() with a bad frame_dt flags it and steps nothing; frames far
// shorter than the sub-step the limits allow (down to 1e-8 s, below settings.min_dt) are carried into later frames
// and leave water at rest at rest; time() is the double clock and includes the carried time.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "scenes/scenes.hpp"
#include "simulation_test_util.hpp"

namespace ps = paintsph;
using ps::real;

namespace {
// The validated resting column, settled for 0.5 s.
ps::simulation settled_column() {
  auto sim = simulation_test::hydrostatic_column();
  for (int f = 0; f < 5; ++f) sim.advance(0.1);
  return sim;
}

real max_speed(const ps::particle_set& p) {
  real v = 0;
  for (const auto& u : p.velocities()) v = std::max(v, u.norm());
  return v;
}
}  // namespace

TEST_CASE("advance flags a NaN, infinite, zero or negative frame and steps nothing", "[simulation][frame]") {
  auto sim = settled_column();
  const double t0 = sim.time();
  const auto x0 = std::vector<ps::vec3>(sim.particles().positions().begin(), sim.particles().positions().end());
  for (const double dt : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                          -std::numeric_limits<double>::infinity(), 0.0, -0.01}) {
    INFO("frame_dt " << dt);
    const auto r = sim.advance(dt);
    CHECK(r.invalid_frame_dt);
    CHECK(r.any_flag());
    CHECK(r.substeps == 0);
    CHECK(sim.time() == t0);
  }
  CHECK(std::equal(x0.begin(), x0.end(), sim.particles().positions().begin()));
  const auto ok = sim.advance(0.01);
  CHECK_FALSE(ok.invalid_frame_dt);
}

TEST_CASE("frames far shorter than the stable sub-step leave resting water at rest", "[simulation][frame]") {
  auto sim = settled_column();
  const real v0 = max_speed(sim.particles());
  // Before item 5, one 1e-8 s frame turned this column into particles at 2,880 m/s.
  for (const double frame : {1e-8, 1e-7, 1e-6, 1e-5, 1e-4}) {
    const double t0 = sim.time();
    std::size_t substeps = 0;
    for (int k = 0; k < 20; ++k) {
      const auto r = sim.advance(frame);
      REQUIRE_FALSE(r.non_finite_state);
      substeps += r.substeps;
      // Carried time never exceeds the shortest allowed sub-step, so the state trails time() by less than it.
      CHECK(sim.carried_time() <= static_cast<double>(sim.settings().min_substep_fraction * sim.settings().max_dt));
      CHECK(r.frame_carried == (sim.carried_time() > 0));
    }
    const real v = max_speed(sim.particles());
    fmt::print("20 frames of {:.0e} s: {} sub-steps, fastest particle {:.4f} m/s (was {:.4f} m/s after settling)\n", frame, substeps,
               static_cast<double>(v), static_cast<double>(v0));
    CHECK(v < std::max(real(2) * v0, real(0.05)));
    CHECK(sim.time() == Approx(t0 + 20 * frame).epsilon(1e-9));
  }
  // The natural loop toward a target time ends on the target, the clock being double.
  const double target = sim.time() + 0.05;
  int frames = 0;
  while (sim.time() < target && frames < 100) {
    sim.advance(std::min(1.0 / 60, target - sim.time()));
    ++frames;
  }
  CHECK(frames < 100);
  CHECK(sim.time() == Approx(target).epsilon(1e-12));
  // A normal frame steps the carried time too.
  sim.advance(0.02);
  CHECK(sim.carried_time() == 0);
  CHECK(max_speed(sim.particles()) < std::max(real(2) * v0, real(0.05)));
}
