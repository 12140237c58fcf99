// Game-friendly control (issue 18, item 4): step_report::times gives the wall time of each stage, and
// advance_limits caps one call's sub-steps and wall time; a frame cut short is flagged and its rest dropped.
#include <catch2/catch.hpp>

#include <limits>
#include <vector>

#include "scenes/scenes.hpp"
#include "simulation_test_util.hpp"

namespace ps = paintsph;
using ps::real;

namespace {
double sum_of_stages(const ps::stage_times& t) {
  return t.neighbors + t.density + t.viscosity + t.elasticity + t.surface_tension + t.pressure + t.integrate + t.diffusion + t.absorption +
         t.removal;
}
}  // namespace

TEST_CASE("step_report times each stage and the stages add up to at most the whole call", "[simulation][budget]") {
  auto sim = simulation_test::hydrostatic_column();
  const auto r = sim.advance(0.02);
  REQUIRE(r.substeps > 0);
  const auto& t = r.times;
  // The policies of this scene: neighbours, density, explicit viscosity, PCISPH, integration; no elasticity,
  // surface tension, diffusion or absorption, whose stages take no reading.
  CHECK(t.neighbors > 0);
  CHECK(t.density > 0);
  CHECK(t.viscosity > 0);
  CHECK(t.pressure > 0);
  CHECK(t.integrate > 0);
  CHECK(t.removal >= 0);
  CHECK(t.elasticity == 0);
  CHECK(t.surface_tension == 0);
  CHECK(t.diffusion == 0);
  CHECK(t.absorption == 0);
  CHECK(sum_of_stages(t) <= t.total);
  // A flagged call that steps nothing takes no stage time.
  const auto bad = sim.advance(-1);
  CHECK(sum_of_stages(bad.times) == 0);
}

TEST_CASE("advance_limits caps the sub-steps of one call and drops the rest of the frame", "[simulation][budget]") {
  auto sim = simulation_test::hydrostatic_column();
  const auto free_run = simulation_test::hydrostatic_column().advance(0.1);
  REQUIRE(free_run.substeps > 3);
  const double t0 = sim.time();
  ps::advance_limits limits;
  limits.max_substeps = 3;
  const auto r = sim.advance(0.1, limits);
  CHECK(r.substeps == 3);
  CHECK(r.frame_incomplete);
  CHECK(sim.time() == Approx(t0 + static_cast<double>(r.simulated)).epsilon(1e-6));
  CHECK(sim.time() < t0 + 0.1);
  // The next call starts where this one stopped.
  const auto next = sim.advance(0.01);
  CHECK_FALSE(next.frame_incomplete);
  // The settings' cap still applies when the call's is larger.
  ps::advance_limits loose;
  loose.max_substeps = 1000000;
  CHECK_FALSE(sim.advance(0.01, loose).frame_incomplete);
}

TEST_CASE("advance_limits stops a call at its wall-time budget after at least one sub-step", "[simulation][budget]") {
  auto sim = simulation_test::hydrostatic_column();
  ps::advance_limits limits;
  limits.max_seconds = 1e-9;  // less than any sub-step takes: exactly one runs
  const auto r = sim.advance(0.1, limits);
  CHECK(r.substeps == 1);
  CHECK(r.frame_incomplete);
  CHECK(r.simulated > 0);
  limits.max_seconds = 0;  // off
  CHECK_FALSE(sim.advance(0.01, limits).frame_incomplete);
}

TEST_CASE("advance_limits with a bad wall-time budget is refused before anything changes", "[simulation][budget]") {
  auto sim = simulation_test::hydrostatic_column();
  sim.advance(0.01);
  const double t0 = sim.time();
  const std::vector<ps::vec3> x0(sim.particles().positions().begin(), sim.particles().positions().end());
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), -1.0, std::numeric_limits<double>::infinity(), 2e6}) {
    INFO("max_seconds " << bad);
    ps::advance_limits limits;
    limits.max_seconds = bad;
    CHECK_THROWS_WITH(sim.advance(0.01, limits), Catch::Contains("advance_limits.max_seconds") && Catch::Contains("a finite value in [0"));
  }
  CHECK(sim.time() == t0);
  CHECK(std::equal(x0.begin(), x0.end(), sim.particles().positions().begin()));
}
