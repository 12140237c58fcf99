// Jackson Pollock drip painting (Lee et al. 2013, §6, Figure 6): acrylic binder (Table 1: mu_v = 80,
// mu_e = 1000, omega_D = 0.001, r_c = 0, gamma = 0.028, mapped in scenes/pollock.hpp) in several colours,
// poured and dripped from moving nozzles onto a canvas that absorbs nothing.
//
//   pollock [--spacing m] [--duration s] [--fps n] [--out folder] [--threads n] [--full]
//     defaults: 2.5 mm spacing, 2 s, 30 fps, out/pollock; --full: 1.25 mm, 1.4 s (about 53,000 particles)
//
// Writes into --out: canvas_NNNN.png (Kubelka–Munk image of the canvas from above, every frame),
// canvas_lit.png (the last frame lit, 1024 pixels wide: the paint's relief, gloss and cast shadows on a woven
// canvas; render/lit.hpp), paint_NNNN.ply (surface mesh of the paint, every 15th frame and the last), summary.json.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include <fmt/format.h>

#include <example_cli.hpp>
#include <paintsph/io/ply.hpp>
#include <paintsph/io/png.hpp>
#include <paintsph/render/lit.hpp>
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

// The lit view of the canvas, `width` pixels across the view's extent: the paint's thickness (its rest volume per
// area, splatted at the render resolution, ending at a contact line half a spacing thick) standing on a woven
// canvas; its colour is the paint's near the top (opaque acrylic: the rope on top hides the one below), composited
// by Kubelka-Munk over the canvas's albedo; glossy where it stands thick, lit from the upper left at 40 degrees.
// `ms` gets the time of the whole lit image: splats, canvas texture, Kubelka-Munk and lighting.
template <class Sim>
ps::image lit_canvas(const Sim& sim, const ps::scenes::pollock& scene, const ps::scenes::painting_view& view, std::size_t width,
                     double& ms) {
  const auto t0 = std::chrono::steady_clock::now();
  const real extent = static_cast<real>(view.grid.columns) * view.grid.cell;
  const ps::scenes::painting_view hires = [&] {
    ps::scenes::painting_view v = ps::scenes::view_of_paper(sim, extent / static_cast<real>(width));
    v.support = view.support;
    v.max_height = view.max_height;
    return v;
  }();
  const auto w = static_cast<std::size_t>(hires.grid.columns), h = static_cast<std::size_t>(hires.grid.rows);

  // The paint on the canvas: rest volumes m / rho0; paint still in flight (above max_height) left out.
  const ps::particle_set& f = sim.particles();
  std::vector<real> rest(f.size());
  std::vector<std::uint8_t> skip(f.size());
  for (std::size_t i = 0; i < f.size(); ++i) {
    rest[i] = sim.materials()[f.materials()[i]].rest_density;
    skip[i] = f.positions()[i].y() - hires.grid.surface_y > hires.max_height ? 1 : 0;
  }
  const ps::splat::particle_source paint{f.positions(), f.masses(), rest, 0, skip};
  ps::splat::splat_settings st;
  st.support = 2 * scene.spacing;  // the simulation's h: a smooth surface for the normals
  const ps::splat::map2 thickness = ps::render::paint_thickness(paint, hires.plane(), st, real(0.5) * scene.spacing);
  st.support = hires.support;
  const std::size_t k = f.pigment_count();
  const ps::splat::map2 top =
      ps::render::top_field(paint, ps::splat::field_view::multi(f.concentrations(), k), thickness, real(0.5) * scene.spacing, st);
  // Pigment per area, kg/m^2: the top layer's concentrations through the whole thickness (the paint is opaque).
  std::vector<real> pigment(w * h * k);
  for (std::size_t p = 0; p < w * h; ++p)
    for (std::size_t q = 0; q < k; ++q) pigment[p * k + q] = top.values()[p * k + q] * scene.paint(0).rest_density * thickness.values()[p];

  ps::render::paper_settings cs;  // cotton duck canvas: 1 mm threads, 0.15 mm of relief
  cs.width = w;
  cs.height = h;
  cs.pixel_size = hires.grid.cell;
  cs.kind = ps::render::paper_kind::canvas;
  cs.relief = real(1.5e-4);
  cs.grain_size = real(1e-3);
  cs.roughness = real(0.4);
  cs.albedo = scene.canvas_colour;
  cs.albedo_variation = real(0.12);
  const ps::render::paper_surface canvas = ps::render::paper_texture(cs);

  ps::render::km_input in;
  in.width = w;
  in.height = h;
  in.layers.push_back(pigment);
  in.paper_map = canvas.albedo;
  const std::vector<real> colour = ps::render::kubelka_munk_reflectance(in, scene.km());
  const std::vector<real> surface = ps::render::paint_surface(canvas.heights, thickness.values());
  // Acrylic is glossy where it stands thick; where it thins out at its edge it is as matte as the canvas.
  std::vector<real> gloss(w * h);
  for (std::size_t p = 0; p < gloss.size(); ++p) gloss[p] = std::clamp(thickness.values()[p] / scene.spacing, real(0), real(1));
  ps::render::lit_settings ls;
  ls.pixel_size = hires.grid.cell;
  ls.shininess = 40;
  ls.specular = real(0.5);
  ps::image img = ps::render::lit_image({w, h, surface, colour, gloss}, ls);
  ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return img;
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
  double lit_ms = 0;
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
    if (f == frames) {
      ps::image lit;
      clock.time("lit render", [&] { lit = lit_canvas(sim, scene, scene.view(sim), 1024, lit_ms); });
      clock.time("output", [&] { ps::io::write_png(o.out / "canvas_lit.png", lit); });
    }
    clock.time("output", [&] { ps::io::write_png(o.out / fmt::format("canvas_{:04d}.png", f), img); });
    if (f % 15 == 0 || f == frames) {
      ps::render::triangle_mesh mesh;
      clock.time("surface", [&] { mesh = ps::render::extract_surface({sim.particles().positions(), {}, {}}, surf); });
      clock.time("output", [&] { ps::io::write_mesh_ply(o.out / fmt::format("paint_{:04d}.ply", f), mesh); });
      ++meshes;
    }
    const ps::scenes::painting_totals now = ps::scenes::measure_totals(sim);
    worst.keep_worst(ps::scenes::compare_totals(now, scene.budget()));
    worst_mass = std::max(worst_mass, std::abs(now.liquid_mass - scene.budget().liquid_mass) / scene.budget().liquid_mass);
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
  fmt::print("lit image (canvas_lit.png, 1024 px): {:.0f} ms with its splats and canvas texture\n", lit_ms);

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
  j["lit_render_ms"] = lit_ms;
  example::write_summary(o.out / "summary.json", j);
  fmt::print("wrote {} K-M frames, canvas_lit.png, {} meshes and summary.json to {}\n", frames, meshes, o.out.string());
  return solver.any_flag ? 1 : 0;
}
