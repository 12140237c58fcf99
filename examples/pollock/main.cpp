// Jackson Pollock drip painting (Lee et al. 2013, §6, Figure 6): acrylic binder (Table 1: mu_v = 80,
// mu_e = 1000, omega_D = 0.001, r_c = 0, gamma = 0.028, mapped in scenes/pollock.hpp) in several colours,
// poured and dripped from moving nozzles onto a canvas that absorbs nothing.
//
//   pollock [--spacing m] [--duration s] [--fps n] [--out folder] [--threads n] [--full]
//     defaults: 2.5 mm spacing, 2 s, 30 fps, out/pollock; --full: 1.25 mm, 1.4 s (about 53,000 particles)
//
// Writes into --out: canvas_NNNN.png (Kubelka–Munk image of the canvas from above, every frame),
// paint_NNNN.ply (surface mesh of the paint, every 15th frame and the last), summary.json.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include <fmt/format.h>

#include <example_cli.hpp>
#include <paintsph/io/ply.hpp>
#include <paintsph/io/png.hpp>
#include <paintsph/render/surface.hpp>
#include "scenes/pollock.hpp"

namespace ps = paintsph;
using ps::real;

namespace {

// Nearest-neighbour enlargement so that small canvases give a viewable PNG.
ps::image enlarge(const ps::image& in, std::size_t factor) {
  if (factor <= 1) return in;
  ps::image out(in.width() * factor, in.height() * factor);
  for (std::size_t y = 0; y < out.height(); ++y)
    for (std::size_t x = 0; x < out.width(); ++x) out.at(x, y) = in.at(x / factor, y / factor);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const example::session run =
      example::start(argc, argv, "pollock",
                     {.spacing = 0.0025, .duration = 2.0, .fps = 30, .out = "out/pollock", .full_spacing = 0.00125, .full_duration = 1.4});
  const example::options& o = run.opts;

  ps::scenes::pollock scene;
  scene.spacing = static_cast<real>(o.spacing);
  ps::simulation_builder<ps::scenes::pollock_policies> builder;
  ps::scenes::pollock_simulation sim = [&] {
    try {
      return scene.configure(builder).build();
    } catch (const ps::config_error& e) {
      fmt::print(stderr, "pollock: {}\n", e.what());
      std::exit(2);
    }
  }();
  std::filesystem::create_directories(o.out);
  const std::size_t canvas_particles = sim.boundary().size(), primed = sim.particles().size();
  const real frame_dt = static_cast<real>(1.0 / o.fps);
  const auto frames = static_cast<std::size_t>(std::ceil(o.duration * o.fps - 1e-9));
  const ps::fluid_material paint = scene.paint(0);
  fmt::print("pollock: spacing {:.2f} mm, canvas {:.0f} x {:.0f} mm ({} particles), {} colours, {} frames of {:.4f} s\n", o.spacing * 1e3,
             static_cast<double>(scene.canvas_width) * 1e3, static_cast<double>(scene.canvas_depth) * 1e3, canvas_particles,
             scene.colours.size(), frames, static_cast<double>(frame_dt));
  fmt::print("paint: nu = {} m^2/s, mu_e = {} m^2/s^2, omega_D = {:.1e} m^3/s, gamma = {} N/m, r_c = 0 (no absorption)\n",
             static_cast<double>(paint.kinematic_viscosity), static_cast<double>(paint.elasticity),
             static_cast<double>(paint.diffusivity_weight), static_cast<double>(paint.surface_tension));

  example::stage_clock clock;
  example::solver_totals solver;
  ps::render::surface_settings surf;
  surf.cell_size = real(0.5) * scene.spacing;
  surf.particle_radius = real(0.5) * scene.spacing;
  surf.kernel_radius = 2 * scene.spacing;
  const ps::render::km_settings km = scene.km();
  std::size_t meshes = 0, flagged_frames = 0;
  double max_height = 0;
  ps::scenes::conservation_error worst{};
  double worst_mass = 0;
  const auto t_start = std::chrono::steady_clock::now();
  for (std::size_t f = 1; f <= frames; ++f) {
    const auto t0 = std::chrono::steady_clock::now();
    ps::step_report rep;
    clock.time("simulation", [&] {
      scene.emit(sim, frame_dt);
      rep = sim.advance(frame_dt);
    });
    solver.add(rep);
    if (rep.any_flag()) ++flagged_frames;
    const double frame_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    example::progress(f, frames, static_cast<double>(sim.time()), rep, frame_ms, elapsed, sim.particles().size());

    ps::image img;
    clock.time("render", [&] {
      const auto view = scene.view(sim);
      const ps::splat::map2 pigment = ps::scenes::pigment_map(sim, view);
      img = enlarge(ps::scenes::render_painting(pigment, km),
                    (480 + static_cast<std::size_t>(pigment.width()) - 1) / static_cast<std::size_t>(pigment.width()));
      if (f == frames) {
        const ps::splat::map2 height = ps::scenes::height_map(sim, view);
        for (const real h : height.values()) max_height = std::max(max_height, static_cast<double>(h));
      }
    });
    clock.time("output", [&] { ps::io::write_png(o.out / fmt::format("canvas_{:04d}.png", f), img); });
    if (f % 15 == 0 || f == frames) {
      ps::render::triangle_mesh mesh;
      clock.time("surface", [&] { mesh = ps::render::extract_surface({sim.particles().positions(), {}, {}}, surf); });
      clock.time("output", [&] { ps::io::write_mesh_ply(o.out / fmt::format("paint_{:04d}.ply", f), mesh); });
      ++meshes;
    }
    const auto err = ps::scenes::compare_totals(ps::scenes::measure_totals(sim), scene.budget());
    worst.pigment = std::max(worst.pigment, err.pigment);
    worst.liquid_volume = std::max(worst.liquid_volume, err.liquid_volume);
    const double mass = ps::scenes::measure_totals(sim).liquid_mass;
    worst_mass = std::max(worst_mass, std::abs(mass - scene.budget().liquid_mass) / scene.budget().liquid_mass);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  const std::size_t paint_particles = sim.particles().size();
  const double nf = static_cast<double>(std::max<std::size_t>(frames, 1));
  const double per_sim = clock.total("simulation") / nf,
               per_surface = clock.total("surface") / static_cast<double>(std::max<std::size_t>(meshes, 1));
  const double per_render = clock.total("render") / nf, per_output = clock.total("output") / nf;
  fmt::print("\n{} paint particles ({} primed + {} emitted) + {} canvas particles = {} in all\n", paint_particles, primed,
             paint_particles - primed, canvas_particles, paint_particles + canvas_particles);
  double asked = 0;
  for (const auto& n : scene.nozzles()) asked += n.requested_volume();
  const double emitted_volume = static_cast<double>(paint_particles - primed) * std::pow(o.spacing, 3);
  fmt::print("nozzles emitted {:.3e} m^3 of the {:.3e} m^3 asked for ({:.0f}%; a nozzle waits while the stream under it is held back)\n",
             emitted_volume, asked, 100 * emitted_volume / asked);
  fmt::print(
      "wall time per frame: simulation {:.3f} s (paper: 57 s), surface {:.3f} s per meshed frame (paper: surfaces + "
      "pigment fields 61 s), K-M render {:.3f} s, file output {:.3f} s; total {:.1f} s\n",
      per_sim, per_surface, per_render, per_output, wall);
  fmt::print("conservation (worst over frames): pigment {:.2e}, liquid volume {:.2e}, liquid mass {:.2e} relative\n", worst.pigment,
             worst.liquid_volume, worst_mass);
  fmt::print("tallest standing paint: {:.2f} mm; {} frames with step flags\n", max_height * 1e3, flagged_frames);

  nlohmann::json j;
  j["scene"] = "pollock";
  j["paper"] = {{"figure", "Lee et al. 2013, Figure 6"},
                {"paint_particles", 29263},
                {"paper_particles", 20716},
                {"simulation_s_per_frame", 57},
                {"surface_and_pigment_s_per_frame", 61}};
  j["options"] = {{"spacing_m", o.spacing}, {"duration_s", o.duration}, {"fps", o.fps}, {"full", o.full}, {"threads", o.threads}};
  j["particles"] = {{"paint", paint_particles},
                    {"paint_primed", primed},
                    {"paint_emitted", paint_particles - primed},
                    {"canvas", canvas_particles},
                    {"total", paint_particles + canvas_particles}};
  j["nozzles"] = {{"emitted_volume_m3", emitted_volume}, {"requested_volume_m3", asked}};
  j["frames"] = frames;
  j["meshes"] = meshes;
  j["wall_time_s"] = wall;
  j["wall_time_per_frame_s"] = clock.per_frame(frames);
  j["surface_s_per_meshed_frame"] = per_surface;
  j["solver"] = solver.to_json();
  j["frames_with_flags"] = flagged_frames;
  j["conservation_relative_error"] = {{"pigment", worst.pigment}, {"liquid_volume", worst.liquid_volume}, {"liquid_mass", worst_mass}};
  j["max_standing_height_m"] = max_height;
  example::write_summary(o.out / "summary.json", j);
  fmt::print("wrote {} K-M frames, {} meshes and summary.json to {}\n", frames, meshes, o.out.string());
  return solver.any_flag ? 1 : 0;
}
