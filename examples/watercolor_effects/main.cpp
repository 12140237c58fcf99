// watercolor_effects: one sheet, five panels, the watercolor effects as physics (shared/scenes/watercolor_effects.hpp):
// edge darkening of a drying drop, wet-on-wet bleeding, a bloom, granulation and a glaze, side by side.
//
// Writes watercolor_effects.png (Kubelka-Munk of the paper seen from above: the active pigment layer over the dried
// one, one pixel per map cell, enlarged), watercolor_effects_lit.png (the same lit, 1280 pixels wide, on the paper's
// own height texture where it has one: render/lit.hpp) and summary.json (the measured figure of every panel,
// conservation errors, wall time by stage).
//
//   watercolor_effects [--spacing m] [--duration s] [--fps n] [--out folder] [--threads n] [--full]
//          (default 0.5 mm, 3.5 s, 10 fps, out/watercolor_effects; --full: 0.35 mm)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <paintsph/output.hpp>
#include "scenes/painting.hpp"
#include "scenes/watercolor_effects.hpp"

#include "example_cli.hpp"

namespace ps = paintsph;
using ps::real;

namespace {

using scene_type = ps::scenes::watercolor_effects;
using sim_type = ps::basic_simulation<scene_type::policies_type>;

// The sheet lit, `width` pixels across: the active layer over the dried one composited by Kubelka-Munk over the
// paper's albedo (a mild cold-press texture), on a surface whose relief is the physics' height texture in the
// granulation panel and the mild texture elsewhere, lit from the upper left at 30 degrees.
ps::image lit_sheet(const sim_type& sim, const scene_type& scene, const ps::scenes::painting_view& view, std::size_t width, double& ms) {
  const auto t0 = std::chrono::steady_clock::now();
  const ps::splat::map2 top = ps::scenes::pigment_map(sim, view), under = ps::scenes::dried_pigment_map(sim, view, 0);
  const auto cw = static_cast<std::size_t>(top.width()), ch = static_cast<std::size_t>(top.height());
  const std::size_t w = width, h = std::max<std::size_t>(1, width * ch / cw);
  const real pixel = view.grid.cell * static_cast<real>(cw) / static_cast<real>(w);
  const std::vector<real> a = ps::render::resample_bilinear(top.values(), cw, ch, top.components(), w, h);
  const std::vector<real> b = ps::render::resample_bilinear(under.values(), cw, ch, under.components(), w, h);

  ps::render::paper_settings pp;
  pp.width = w;
  pp.height = h;
  pp.pixel_size = pixel;
  pp.kind = ps::render::paper_kind::cold_press;
  pp.relief = real(1e-5);
  pp.grain_size = real(1e-3);
  pp.albedo = scene.km_settings().paper;
  pp.albedo_variation = real(0.04);
  ps::render::paper_surface paper = ps::render::paper_texture(pp);
  const ps::paper_material grained = scene.paper(false, true);
  for (std::size_t y = 0; y < h; ++y)
    for (std::size_t x = 0; x < w; ++x) {
      const real px = view.grid.origin.x() + (static_cast<real>(x) + real(0.5)) * pixel;
      const real pz = view.grid.origin.y() + (static_cast<real>(y) + real(0.5)) * pixel;
      if (std::floor(px / scene.panel_size) == static_cast<real>(scene_type::granulation))
        paper.heights[y * w + x] = grained.height_at(px, pz);
    }
  ps::render::km_input in;
  in.width = w;
  in.height = h;
  in.layers = {a, b};
  in.paper_map = paper.albedo;
  const std::vector<real> colour = ps::render::kubelka_munk_reflectance(in, scene.km_settings());
  const std::vector<real> gloss(w * h, real(0));
  ps::render::lit_settings ls;
  ls.pixel_size = pixel;
  ls.to_light = ps::vec3(-1, -1, real(0.82));
  ps::image img = ps::render::lit_image({w, h, paper.heights, colour, gloss}, ls);
  ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return img;
}

// The flat view: one pixel per map cell, enlarged `zoom` times (nearest).
ps::image flat_sheet(const sim_type& sim, const scene_type& scene, const ps::scenes::painting_view& view, std::size_t zoom) {
  const ps::splat::map2 top = ps::scenes::pigment_map(sim, view), under = ps::scenes::dried_pigment_map(sim, view, 0);
  ps::render::km_input in;
  in.width = static_cast<std::size_t>(top.width());
  in.height = static_cast<std::size_t>(top.height());
  in.layers = {top.values(), under.values()};
  const ps::image small = ps::render::kubelka_munk(in, scene.km_settings());
  ps::image out(small.width() * zoom, small.height() * zoom);
  for (std::size_t y = 0; y < out.height(); ++y)
    for (std::size_t x = 0; x < out.width(); ++x) out.at(x, y) = small.at(x / zoom, y / zoom);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const example::session run = example::start(
      argc, argv, "watercolor_effects",
      {.spacing = 5e-4, .duration = 3.5, .fps = 10, .out = "out/watercolor_effects", .full_spacing = 3.5e-4, .full_duration = 3.5});
  const example::options& o = run.opts;

  scene_type scene;
  scene.spacing = static_cast<real>(o.spacing);
  sim_type sim = [&] {
    ps::simulation_builder<scene_type::policies_type> b;
    scene.configure(b);
    return b.build();
  }();
  fmt::print("watercolor_effects: {} paper particles, spacing {:.2f} mm, five {:.0f} mm panels, {:.2f} s\n", sim.boundary().size(),
             o.spacing * 1e3, static_cast<double>(scene.panel_size) * 1e3, o.duration);
  std::filesystem::create_directories(o.out);

  ps::scenes::painting_totals expected = ps::scenes::measure_totals(sim);
  const ps::scenes::painting_view view = ps::scenes::view_of_paper(sim);
  example::stage_clock clock;
  example::solver_totals solver;
  ps::scenes::conservation_error worst;
  const std::size_t frames = static_cast<std::size_t>(std::max(1.0, std::round(o.duration * o.fps)));
  const real frame_dt = static_cast<real>(o.duration / static_cast<double>(frames));
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t peak_fluid = sim.particles().size();
  double events_until = -1;  // the time line's events up to here have run
  for (std::size_t f = 1; f <= frames; ++f) {
    clock.time("events", [&] { scene.before_frame(sim, static_cast<double>(frame_dt), events_until, expected); });
    peak_fluid = std::max(peak_fluid, sim.particles().size());
    ps::step_report r;
    const auto f0 = std::chrono::steady_clock::now();
    clock.time("simulation", [&] { r = sim.advance(frame_dt); });
    const double frame_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - f0).count();
    solver.add(r);
    clock.time("accounting", [&] { worst.keep_worst(ps::scenes::compare_totals(ps::scenes::measure_totals(sim), expected)); });
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    example::progress(f, frames, sim.time(), r, frame_ms, elapsed, sim.particles().size());
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const std::size_t zoom = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(1000.0 / view.grid.columns)));
  clock.time("output", [&] { ps::io::write_png(o.out / "watercolor_effects.png", flat_sheet(sim, scene, view, zoom)); });
  double lit_ms = 0;
  ps::image lit;
  clock.time("lit render", [&] { lit = lit_sheet(sim, scene, view, 1280, lit_ms); });
  clock.time("output", [&] { ps::io::write_png(o.out / "watercolor_effects_lit.png", lit); });

  const scene_type::figures fig = scene.measure(sim.absorption_policy().map());
  const auto& st = sim.absorption_policy().statistics();
  fmt::print("1 edge darkening: rose in the outer 20% of the stain / centre {:.2f}\n", fig.ring);
  fmt::print("2 wet-on-wet: {:.1f}% of the rose beyond its drop's edge (the wet-on-dry rose stripe of panel 5: {:.1f}%)\n", 100 * fig.bleed,
             100 * fig.dry_bleed);
  fmt::print("3 bloom: centre {:.2f} of the wash, rim {:.2f}\n", fig.bloom_centre, fig.bloom_rim);
  fmt::print("4 granulation: ultramarine valleys / peaks {:.2f}\n", fig.granulation);
  fmt::print("5 glaze: crossing holds {:.2e} kg/m^2 yellow dried under {:.2e} rose ({:.1e} out of its layer)\n", fig.glaze_under,
             fig.glaze_over, fig.glaze_mixed);
  fmt::print("absorbed {}, dried {} particles, {} still standing; evaporated {:.2f} mm^3\n", st.absorbed, st.dried, sim.particles().size(),
             st.evaporated_volume * 1e9);
  fmt::print("conservation (relative, worst frame): pigment {:.2e}, liquid volume {:.2e}\n", worst.pigment, worst.liquid_volume);
  fmt::print("lit image (1280 px): {:.0f} ms; wall time {:.1f} s ({:.1f} s simulation){}\n", lit_ms, wall, clock.total("simulation"),
             solver.any_flag ? "; some step flags were set" : "");

  nlohmann::json j;
  j["scene"] = "watercolor effects: edge darkening, wet-on-wet, bloom, granulation, glaze";
  j["spacing_m"] = o.spacing;
  j["duration_s"] = o.duration;
  j["frames"] = frames;
  j["particles"] = {{"paper", sim.boundary().size()}, {"fluid_peak", peak_fluid}, {"absorbed", st.absorbed}, {"dried", st.dried}};
  j["figures"] = {{"ring_outer_over_centre", fig.ring},          {"wet_on_wet_bleed_share", fig.bleed},
                  {"wet_on_dry_bleed_share", fig.dry_bleed},     {"bloom_centre_over_wash", fig.bloom_centre},
                  {"bloom_rim_over_wash", fig.bloom_rim},        {"granulation_valley_over_peak", fig.granulation},
                  {"glaze_yellow_under_kg_m2", fig.glaze_under}, {"glaze_blue_over_kg_m2", fig.glaze_over},
                  {"glaze_out_of_layer_kg_m2", fig.glaze_mixed}};
  j["conservation"] = {{"pigment_relative_max", worst.pigment}, {"liquid_volume_relative_max", worst.liquid_volume}};
  j["wall_time_s"] = wall;
  j["wall_time_per_frame_s"] = clock.per_frame(frames);
  j["solver"] = solver.to_json();
  j["lit_render_ms"] = lit_ms;
  example::write_summary(o.out / "summary.json", j);
  fmt::print("sheet: {}\n", std::filesystem::absolute(o.out / "watercolor_effects_lit.png").lexically_normal().string());
  return 0;
}
