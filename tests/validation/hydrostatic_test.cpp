#include <catch2/catch.hpp>

#include <cmath>

#include <fmt/format.h>

#include "paintsph/pressure/wcsph.hpp"
#include "scenes/scenes.hpp"

namespace ps = paintsph;
using ps::real;

namespace {
struct column_errors {
  double pressure_rms = 0;      // RMS over particles of the time-averaged (p - rho0 g (H - y)), relative to rho0 g H
  double instant_rms = 0;       // the same for the last sub-step's pressure alone
  double mean_compression = 0;  // mean of max(0, rho - rho0) / rho0 over all particles
  double max_compression = 0;
  std::size_t crossed = 0;  // particles outside the inner tank
  double deepest = 0;       // farthest a particle centre went past the inner tank's faces, m
  double kinetic_peak = 0, kinetic_end = 0;
  double kinetic_mean = 0;  // mean over the last 1 s (100 samples), J
  double top_share = 0;     // mean share of that energy in the top two particle layers
  double speed_max = 0;     // fastest particle in the last 1 s, m/s
  ps::step_report last;
};

double kinetic_energy(const ps::particle_set& p) {
  double k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) k += 0.5 * static_cast<double>(p.masses()[i] * p.velocities()[i].squaredNorm());
  return k;
}

// Settles for `frames` frames of 0.1 s; the last 10 are advanced in 0.01 s steps and the pressure is
// averaged over those 100 samples (scene.measure with a pressure_deviation).
template <class Sim>
column_errors settle(Sim& sim, const ps::scenes::hydrostatic_column& scene, int frames) {
  column_errors e;
  const auto tank = scene.tank();
  ps::scenes::hydrostatic_column::pressure_deviation average;
  for (int f = 0; f < frames; ++f) {
    const bool sample = f >= frames - 10;
    for (int k = 0; k < (sample ? 10 : 1); ++k) {
      e.last = sim.advance(real(sample ? 0.01 : 0.1));
      REQUIRE_FALSE(e.last.non_finite_state);
      if (sample) {
        average.add(scene, sim.particles());
        e.kinetic_mean += kinetic_energy(sim.particles()) / 100;
        double top = 0, vmax = 0;
        for (std::size_t i = 0; i < sim.particles().size(); ++i) {
          const double v2 = static_cast<double>(sim.particles().velocities()[i].squaredNorm());
          vmax = std::max(vmax, std::sqrt(v2));
          if (sim.particles().positions()[i].y() > scene.height - 2 * scene.spacing)
            top += 0.5 * static_cast<double>(sim.particles().masses()[i]) * v2;
        }
        e.top_share += top / std::max(kinetic_energy(sim.particles()), 1e-300) / 100;
        e.speed_max = std::max(e.speed_max, vmax);
      }
    }
    for (const auto& x : sim.particles().positions()) {
      e.crossed += tank.contains(x) ? 0 : 1;
      e.deepest = std::max(e.deepest, static_cast<double>((tank.lo - x).cwiseMax(x - tank.hi).maxCoeff()));
    }
    e.kinetic_peak = std::max(e.kinetic_peak, kinetic_energy(sim.particles()));
  }
  e.kinetic_end = kinetic_energy(sim.particles());
  e.instant_rms = scene.measure(sim).pressure_rms;
  // The known-answer measurement is the scene's, shared with bench/sweeps/pressure_sweep and resolution_sweep.
  const auto m = scene.measure(sim, &average);
  e.pressure_rms = m.pressure_rms;
  e.mean_compression = m.mean_compression;
  e.max_compression = m.max_compression;
  return e;
}
}  // namespace

TEST_CASE("hydrostatic column (PCISPH)", "[validation][pcisph][long]") {
  ps::scenes::hydrostatic_column scene;
  ps::simulation_builder<> b;
  ps::simulation_settings settings;
  settings.max_dt = real(0.001);
  b.settings(settings);
  scene.configure(b);
  b.pressure({.tolerance = real(0.001)});
  auto sim = b.build();
  const auto e = settle(sim, scene, 20);
  fmt::print(
      "hydrostatic column (PCISPH, eta = 0.1%, {} particles, 2 s): pressure RMS error {:.2f}% of rho0 g H "
      "averaged over the last 1 s ({:.2f}% in the last sub-step alone), "
      "last sub-step compression mean {:.3f}% max {:.3f}% (recomputed {:.3f}% / {:.3f}%), wall crossings {}, "
      "kinetic energy peak {:.2e} J -> {:.2e} J\n",
      sim.particles().size(), 100 * e.pressure_rms, 100 * e.instant_rms, 100 * e.last.mean_density_error, 100 * e.last.max_density_error,
      100 * e.mean_compression, 100 * e.max_compression, e.crossed, e.kinetic_peak, e.kinetic_end);
  CHECK(e.pressure_rms < 0.05);
  CHECK_FALSE(e.last.pressure_not_converged);
  CHECK(e.last.mean_density_error <= real(0.001));
  CHECK(e.crossed == 0);
  // At rest: the residual motion is a jitter under 1% of the column's free-fall speed sqrt(g H), as a mean
  // over the last second (one sub-step's value moved between 0.94% and 1.01% under round-off-sized code
  // changes; the 1 s mean was 0.89%). The jitter is spread through the bulk, not a few surface particles.
  const double v_rms = std::sqrt(2 * e.kinetic_mean / (1000.0 * 0.1 * 0.1 * 0.2));
  INFO("residual rms speed " << v_rms << " m/s");
  fmt::print("  last 1 s: mean kinetic energy {:.2e} J (rms speed {:.4f} m/s), {:.0f}% of it in the top two layers, fastest {:.3f} m/s\n",
             e.kinetic_mean, std::sqrt(2 * e.kinetic_mean / 2.0), 100 * e.top_share, e.speed_max);
  CHECK(e.kinetic_end <= e.kinetic_peak);
  CHECK(v_rms < 0.01 * std::sqrt(9.81 * 0.2));
}

// Item 4 of issue 15: water as a user builds it (water's viscosity, no numerical viscosity, the default settings and
// PCISPH defaults: eta = 1% mean and 1% max compression, equal sub-steps at the gravity limit), 20 layers, 3 s.
TEST_CASE("hydrostatic column at the library defaults (PCISPH)", "[validation][pcisph][long]") {
  ps::scenes::hydrostatic_column scene;
  scene.viscosity = real(1e-6);
  ps::simulation_builder<> b;
  scene.configure(b);
  auto sim = b.build();
  const auto e = settle(sim, scene, 30);
  fmt::print(
      "hydrostatic column (PCISPH defaults, water, {} particles, 3 s): pressure RMS error {:.2f}% of rho0 g H averaged over the last "
      "1 s ({:.2f}% in the last sub-step alone), compression mean {:.3f}% max {:.3f}%, outside the tank {}, kinetic energy peak "
      "{:.2e} J -> {:.2e} J, fastest in the last 1 s {:.3f} m/s, deepest past a wall face {:.2f} spacings\n",
      sim.particles().size(), 100 * e.pressure_rms, 100 * e.instant_rms, 100 * e.mean_compression, 100 * e.max_compression, e.crossed,
      e.kinetic_peak, e.kinetic_end, e.speed_max, e.deepest / static_cast<double>(scene.spacing));
  CHECK(e.pressure_rms < 0.03);
  CHECK(e.max_compression <= 0.01);
  // The jitter of water at rest (about 0.2 m/s at the fastest) can carry a particle centre just past a wall face at
  // a frame's end (3 of the 30 frame ends, measured); none may reach the first wall layer's centre, half a spacing
  // beyond the face (the dam break test's crossing).
  CHECK(e.deepest < 0.5 * static_cast<double>(scene.spacing));
  CHECK_FALSE(e.last.any_flag());
  // No energy pump: the mirrored wall took this column from 2e-3 J to 0.9 J within 0.6 s (docs/architecture.md).
  CHECK(e.kinetic_end < 0.01);
}

TEST_CASE("hydrostatic column holds under WCSPH", "[validation][wcsph][long]") {
  ps::scenes::hydrostatic_column scene;
  ps::simulation_builder<ps::policies<ps::neighbor::uniform_grid, ps::pressure::wcsph>> b;
  scene.configure(b);
  b.pressure({.speed_of_sound = 30});
  auto sim = b.build();
  const auto e = settle(sim, scene, 12);
  fmt::print(
      "hydrostatic column (WCSPH, c = 30 m/s, {} particles, 1.2 s): pressure RMS error {:.2f}% of rho0 g H "
      "averaged over the last 1 s ({:.2f}% in the last sub-step alone), "
      "compression mean {:.3f}% max {:.3f}%, wall crossings {}, kinetic energy peak {:.2e} J -> {:.2e} J\n",
      sim.particles().size(), 100 * e.pressure_rms, 100 * e.instant_rms, 100 * e.mean_compression, 100 * e.max_compression, e.crossed,
      e.kinetic_peak, e.kinetic_end);
  // WCSPH's pressure is an equation of state of a noisy density: at c = 30 m/s it scatters by about a third
  // of rho0 g H around the hydrostatic line (printed above), which is why PCISPH is the default. What it must
  // still do: hold the column at under 1% compression without crossing a wall.
  CHECK(e.mean_compression < 0.01);
  CHECK(e.crossed == 0);
}
