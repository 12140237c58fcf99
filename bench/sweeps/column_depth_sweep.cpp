// Deep resting columns at the library's defaults: water (nu = 1e-6 m^2/s, no numerical viscosity) in the
// hydrostatic tank at 20, 40, 80 and 160 layers, for each pressure solver. Each column rests for `seconds`
// simulated seconds in frames of 0.1 s (the last second in 0.01 s frames, which are also the samples of the
// time-averaged pressure); the CSV row reports flags, particles out of the tank, compression, pressure error,
// iterations per sub-step and the cost, and the time at which a column blew up (a frame that ran at min_dt up to
// max_substeps; the run stops there). This is the long run behind the issue-15 bounds (the default ctest run holds
// the 20-layer column); `--wide` makes the 160-layer column 25 x 25 wide (100k particles).
//
//   column_depth_sweep [--quick | --full] [--out FILE.csv] [--layers 20,40,80,160] [--solver pcisph|dfsph|wcsph|all]
//                      [--seconds 3] [--wide] [--width M: the tank's inner width along x and z, m; 0.05 is the
//                      test's narrow 80-layer column] [--verbose: per frame kinetic energy, densest particle, flag names]
//                      [--pcisph-* | --dfsph-* settings, see parse()]
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "../common/sweep_common.hpp"
#include "../common/thread_counts.hpp"
#include "paintsph/pressure/dfsph.hpp"
#include "paintsph/pressure/wcsph.hpp"
#include "scenes/scenes.hpp"

namespace ps = paintsph;
using ps::real;

namespace {

struct options {
  std::vector<std::size_t> layers{20, 40, 80, 160};
  std::string solver = "pcisph";
  double seconds = 3;
  bool wide = false, verbose = false;
  double width = 0;                            // --width: tank inner width along x and z, m (0: the scene's 0.1 m)
  ps::pressure::pcisph::settings_type pcisph;  // --pcisph-* flags
  ps::pressure::dfsph::settings_type dfsph;    // --dfsph-* flags
  std::string out;
};

struct result {
  std::size_t particles = 0, substeps = 0, iterations = 0, max_iterations = 0, flagged_frames = 0, out = 0;
  double max_compression = 0;  // largest over the sampled frames, recomputed at the frame's positions
  double pressure_rms = 0, instant_rms = 0, wall_s = 0, dt_mean = 0;
  double blew_up_at = -1;  // simulated time (s) of the frame that blew up (ran at min_dt to max_substeps); -1 if it held
};

template <class Policies>
result run(std::size_t layers, const options& o, const typename Policies::pressure_type::settings_type& pressure) {
  ps::scenes::hydrostatic_column scene;
  scene.viscosity = real(1e-6);
  scene.height = static_cast<real>(layers) * scene.spacing;
  if (o.wide && layers >= 160) scene.width = real(0.25);
  if (o.width > 0) scene.width = static_cast<real>(o.width);
  ps::simulation_builder<Policies> b;
  // A held 0.1 s frame takes 50-130 sub-steps; a column that blows up runs 1e-6 s sub-steps, so 2,000 ends its frame
  // (frame_incomplete) within minutes instead of the default 20,000.
  ps::simulation_settings settings;
  settings.max_substeps = 2000;
  b.settings(settings);
  scene.configure(b);
  b.pressure(pressure);
  auto sim = b.build();
  result r;
  r.particles = sim.particles().size();
  ps::scenes::hydrostatic_column::pressure_deviation average;
  const auto t0 = std::chrono::steady_clock::now();
  const int frames = static_cast<int>(std::lround(o.seconds * 10));
  for (int f = 0; f < frames && r.blew_up_at < 0; ++f) {
    const bool sample = f >= frames - 10;
    for (int k = 0; k < (sample ? 10 : 1) && r.blew_up_at < 0; ++k) {
      const auto rep = sim.advance(sample ? 0.01 : 0.1);
      // A blown-up column runs 1e-6 s sub-steps until max_substeps: stop there rather than crawl to the end.
      if (rep.non_finite_state || (rep.dt_at_minimum && rep.frame_incomplete)) r.blew_up_at = sim.time();
      r.substeps += rep.substeps;
      r.iterations += rep.pressure_iterations;
      r.max_iterations = std::max(r.max_iterations, rep.max_pressure_iterations);
      r.flagged_frames += rep.any_flag() ? 1 : 0;
      if (sample) average.add(scene, sim.particles());
      if (o.verbose) {
        double ke = 0, vmax = 0;
        std::size_t above = 0, side = 0;
        const auto tank = scene.tank();
        for (std::size_t i = 0; i < sim.particles().size(); ++i) {
          const auto& x = sim.particles().positions()[i];
          const double v2 = static_cast<double>(sim.particles().velocities()[i].squaredNorm());
          ke += 0.5 * static_cast<double>(sim.particles().masses()[i]) * v2;
          vmax = std::max(vmax, std::sqrt(v2));
          if (!tank.contains(x)) ++(x.y() > tank.hi.y() ? above : side);
        }
        std::size_t densest = 0;
        const auto d = sim.particles().densities();
        for (std::size_t i = 1; i < d.size(); ++i)
          if (d[i] > d[densest]) densest = i;
        const auto& xd = sim.particles().positions()[densest];
        fmt::print(stderr, "  KE {:.3e} J, vmax {:.3f} m/s, out above {} elsewhere {}, densest {:.4f} at ({:.3f}, {:.3f}, {:.3f})\n", ke,
                   vmax, above, side, static_cast<double>(d[densest]), static_cast<double>(xd.x()), static_cast<double>(xd.y()),
                   static_cast<double>(xd.z()));
      }
      if (o.verbose)
        fmt::print(stderr,
                   "  t {:.2f} s: {} sub-steps, dt {:.2e}..{:.2e} s, iterations {} (max {}), compression mean {:.4f} max {:.4f}{}\n",
                   sim.time(), rep.substeps, static_cast<double>(rep.dt_min), static_cast<double>(rep.dt_max), rep.pressure_iterations,
                   rep.max_pressure_iterations, static_cast<double>(rep.mean_density_error), static_cast<double>(rep.max_density_error),
                   rep.any_flag() ? fmt::format(" FLAGGED{}{}{}{}", rep.non_finite_state ? " nan" : "", rep.dt_at_minimum ? " min_dt" : "",
                                                rep.frame_incomplete ? " incomplete" : "", rep.pressure_not_converged ? " cap" : "")
                                  : std::string());
    }
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.instant_rms = scene.measure(sim).pressure_rms;
  const auto m = scene.measure(sim, &average);
  r.pressure_rms = m.pressure_rms;
  r.max_compression = m.max_compression;
  r.out = m.outside;
  r.dt_mean = o.seconds / static_cast<double>(std::max<std::size_t>(r.substeps, 1));
  return r;
}

options parse(int argc, char** argv) {
  options o;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(fmt::format("{} needs a value", a));
      return argv[++i];
    };
    if (a == "--quick") {
      o.layers = {20, 40, 80};
      o.seconds = 1;
    } else if (a == "--full") {
    } else if (a == "--out") {
      o.out = value();
    } else if (a == "--layers") {
      o.layers.clear();
      // A comma-separated list of whole numbers, parsed like --threads lists (each in [1, 1024]).
      o.layers = paintsph_bench::parse_thread_counts(value());
    } else if (a == "--solver") {
      o.solver = value();
    } else if (a == "--width") {
      o.width = std::stod(value());
    } else if (a == "--seconds") {
      o.seconds = std::stod(value());
    } else if (a == "--pcisph-tolerance") {
      o.pcisph.tolerance = static_cast<real>(std::stod(value()));
    } else if (a == "--pcisph-max-tolerance") {
      o.pcisph.max_tolerance = static_cast<real>(std::stod(value()));
    } else if (a == "--pcisph-relaxation") {
      o.pcisph.relaxation = static_cast<real>(std::stod(value()));
    } else if (a == "--pcisph-gravity-dt-factor") {
      o.pcisph.gravity_dt_factor = static_cast<real>(std::stod(value()));
    } else if (a == "--pcisph-cold") {
      o.pcisph.warm_start = false;
    } else if (a == "--pcisph-warm") {
      o.pcisph.warm_start = true;
    } else if (a == "--pcisph-mirrored") {
      o.pcisph.wall = ps::pressure::wall_model::mirrored;
    } else if (a == "--dfsph-tolerance") {
      o.dfsph.tolerance = static_cast<real>(std::stod(value()));
    } else if (a == "--dfsph-max-tolerance") {
      o.dfsph.max_tolerance = static_cast<real>(std::stod(value()));
    } else if (a == "--dfsph-divergence-tolerance") {
      o.dfsph.divergence_tolerance = static_cast<real>(std::stod(value()));
    } else if (a == "--dfsph-max-iterations") {
      o.dfsph.max_iterations = static_cast<std::size_t>(std::stoul(value()));
    } else if (a == "--dfsph-max-divergence-iterations") {
      o.dfsph.max_divergence_iterations = static_cast<std::size_t>(std::stoul(value()));
    } else if (a == "--dfsph-relaxation") {
      o.dfsph.relaxation = static_cast<real>(std::stod(value()));
    } else if (a == "--dfsph-warm-start-factor") {
      o.dfsph.warm_start_factor = static_cast<real>(std::stod(value()));
    } else if (a == "--dfsph-min-correction-time") {
      o.dfsph.min_correction_time = static_cast<real>(std::stod(value()));
    } else if (a == "--dfsph-min-iterations") {
      o.dfsph.min_iterations = static_cast<std::size_t>(std::stoul(value()));
    } else if (a == "--dfsph-min-divergence-iterations") {
      o.dfsph.min_divergence_iterations = static_cast<std::size_t>(std::stoul(value()));
    } else if (a == "--dfsph-cold") {
      o.dfsph.warm_start = false;
    } else if (a == "--dfsph-wall" || a == "--dfsph-divergence-wall") {
      const std::string w = value();
      const auto model = w == "extrapolated" ? ps::pressure::wall_model::extrapolated
                         : w == "mirrored"   ? ps::pressure::wall_model::mirrored
                         : w == "akinci"     ? ps::pressure::wall_model::akinci
                                             : throw std::invalid_argument(fmt::format("{}: extrapolated, mirrored or akinci", a));
      (a == "--dfsph-wall" ? o.dfsph.wall : o.dfsph.divergence_wall) = model;
    } else if (a == "--verbose") {
      o.verbose = true;
    } else if (a == "--wide") {
      o.wide = true;
    } else {
      throw std::invalid_argument(fmt::format("unknown flag {}", a));
    }
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) try {
  const options o = parse(argc, argv);
  paintsph_bench::csv_sink csv(
      o.out,
      "solver,layers,particles,seconds,substeps,dt_mean_s,mean_iterations,max_iterations,flagged_frames,"
      "particles_out,max_compression,pressure_rms_avg,pressure_rms_instant,wall_s,wall_ms_per_simulated_s,blew_up_at_s");
  auto row = [&](std::string_view solver, std::size_t layers, const result& r) {
    csv.row(fmt::format("{},{},{},{},{},{:.3e},{:.2f},{},{},{},{:.5f},{:.5f},{:.5f},{:.2f},{:.1f},{:.3f}", solver, layers, r.particles,
                        o.seconds, r.substeps, r.dt_mean,
                        static_cast<double>(r.iterations) / static_cast<double>(std::max<std::size_t>(r.substeps, 1)), r.max_iterations,
                        r.flagged_frames, r.out, r.max_compression, r.pressure_rms, r.instant_rms, r.wall_s, 1000 * r.wall_s / o.seconds,
                        r.blew_up_at));
  };
  for (const std::size_t layers : o.layers) {
    if (o.solver == "pcisph" || o.solver == "all") row("pcisph", layers, run<ps::policies<>>(layers, o, o.pcisph));
    if (o.solver == "dfsph" || o.solver == "all")
      row("dfsph", layers, run<ps::policies<ps::neighbor::uniform_grid, ps::pressure::dfsph>>(layers, o, o.dfsph));
    if (o.solver == "wcsph" || o.solver == "all")
      row("wcsph", layers,
          run<ps::policies<ps::neighbor::uniform_grid, ps::pressure::wcsph>>(
              layers, o, {.speed_of_sound = static_cast<real>(10 * std::sqrt(9.81 * 0.01 * static_cast<double>(layers)))}));
  }
  return 0;
} catch (const std::exception& e) {
  fmt::print(stderr, "column_depth_sweep: {}\n", e.what());
  return 2;
}
