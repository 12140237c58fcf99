// absorption::lucas_washburn with settings.interval: the paper steps once per interval instead of every sub-step.
#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <catch2/catch.hpp>

#include "absorption/drop_scene.hpp"

namespace ps = paintsph;
using ps::real;

namespace {

// A drop soaking in with the paper stepping every `interval` s (0 = every sub-step): the sheet's liquid after each
// 5 ms frame, and the largest conservation errors.
struct interval_run {
  std::vector<double> soaked;  // liquid in the sheet after each frame, m^3
  std::size_t absorbed = 0;    // particles absorbed by the end
  double pigment_error = 0;    // largest |fluid + map - initial| / initial of pigment 0 over the frames
  double liquid_error = 0;     // largest |fluid + wetness + residue - initial| / initial over the frames
};

interval_run drop_with_interval(real interval, int frames) {
  ps::fluid_material paint = drop_scene::watercolor();
  paint.absorbable_fraction = real(0.7);  // 30% binder residue
  ps::absorption::lucas_washburn::settings_type a;
  a.interval = interval;
  auto sim = drop_scene::build(drop_scene::absorbent_paper(), paint, real(0.006), real(0.009), a);
  const double p0 = drop_scene::fluid_pigment(sim, 0), v0 = drop_scene::fluid_volume(sim);
  interval_run r;
  for (int frame = 0; frame < frames; ++frame) {
    REQUIRE_FALSE(sim.advance(real(0.005)).non_finite_state);
    const auto& map = sim.absorption_policy().map();
    r.soaked.push_back(map.total_wetness_volume());
    r.pigment_error = std::max(r.pigment_error, std::abs(drop_scene::fluid_pigment(sim, 0) + map.total_pigment(0) - p0) / p0);
    r.liquid_error = std::max(r.liquid_error,
                              std::abs(drop_scene::fluid_volume(sim) + map.total_wetness_volume() + map.total_residue_volume() - v0) / v0);
  }
  r.absorbed = sim.absorption_policy().statistics().absorbed;
  return r;
}

}  // namespace

TEST_CASE("a paper interval of several sub-steps conserves and soaks in as fast as every sub-step", "[absorption][interval]") {
  // The drop of the conservation test (max_dt 1 ms) for 0.15 s, with the paper stepping every sub-step and every 5 ms.
  const interval_run every = drop_with_interval(0, 30), five = drop_with_interval(real(0.005), 30);
  // When the sheet held `share` of the drop's final soaked volume (linear between frames; frame f ends at (f + 1) 5 ms), s.
  const auto when = [](const std::vector<double>& soaked, double share) {
    const double target = share * soaked.back();
    for (std::size_t f = 1; f < soaked.size(); ++f)
      if (soaked[f] >= target) return 0.005 * (static_cast<double>(f) + (target - soaked[f - 1]) / (soaked[f] - soaked[f - 1]) + 1);
    return 0.0;
  };
  std::string line;
  for (std::size_t f = 0; f < every.soaked.size(); ++f) line += fmt::format(" {:.3f}/{:.3f}", every.soaked[f] * 1e6, five.soaked[f] * 1e6);
  const double e50 = when(every.soaked, 0.5), f50 = when(five.soaked, 0.5), e90 = when(every.soaked, 0.9), f90 = when(five.soaked, 0.9);
  fmt::print(
      "paper interval: sheet liquid (cm^3) every sub-step / every 5 ms, per 5 ms frame:{}\n  half soaked at {:.1f} / {:.1f} ms, 90% at "
      "{:.1f} / {:.1f} ms; absorbed {} / {}; conservation pigment {:.1e} / {:.1e}, liquid {:.1e} / {:.1e}\n",
      line, 1e3 * e50, 1e3 * f50, 1e3 * e90, 1e3 * f90, every.absorbed, five.absorbed, every.pigment_error, five.pigment_error,
      every.liquid_error, five.liquid_error);
  REQUIRE(every.absorbed > 800);
  CHECK(five.pigment_error < 1e-5);
  CHECK(five.liquid_error < 1e-5);
  // The fronts are exact for any step; contact and removal are sampled once per interval. The splashing drop's 90%
  // time is not asserted: it moves by 8% between the paper stepping every sub-step and every 1 ms (the same
  // sub-steps, a rounding apart), and over 64-79 ms for intervals of 1-10 ms with no trend; its half time stays
  // within 41.5-43.3 ms. The known answer is the puddle's (tests/validation/absorption_test.cpp).
  CHECK(std::abs(f50 / e50 - 1) < 0.1);
  CHECK(five.soaked.back() == Approx(every.soaked.back()).epsilon(1e-6));
  CHECK(five.absorbed == every.absorbed);
}

TEST_CASE("a checkpoint taken between paper steps continues bitwise", "[absorption][interval]") {
  ps::absorption::lucas_washburn::settings_type a;
  a.interval = real(0.004);
  const auto make = [&] { return drop_scene::build(drop_scene::absorbent_paper(), drop_scene::watercolor(), real(0.004), real(0.006), a); };
  auto sim = make();
  // Frames of 2.5 ms against an interval of 4 ms: the checkpoint falls between two paper steps.
  for (int frame = 0; frame < 7; ++frame) REQUIRE_FALSE(sim.advance(real(0.0025)).non_finite_state);
  REQUIRE(sim.absorption_policy().map().total_wetness_volume() > 0);
  std::vector<std::byte> saved;
  sim.save_state(saved);
  auto copy = make();
  copy.restore_state(std::span<const std::byte>(saved));
  for (int frame = 0; frame < 6; ++frame) {
    REQUIRE_FALSE(sim.advance(real(0.0025)).non_finite_state);
    REQUIRE_FALSE(copy.advance(real(0.0025)).non_finite_state);
  }
  CHECK(ps::state_hash(copy) == ps::state_hash(sim));
}

TEST_CASE("the paper interval is validated", "[absorption][interval]") {
  ps::absorption::lucas_washburn::settings_type a;
  for (const real bad : {real(-1e-3), real(1.5), std::numeric_limits<real>::quiet_NaN()}) {
    a.interval = bad;
    CHECK_THROWS_WITH(a.validate(), Catch::Contains("absorption.interval"));
  }
  a.interval = real(1) / 60;
  CHECK_NOTHROW(a.validate());
}
