// logo_into_solvent: the paper's Figure 8 (Lee et al. 2013, §6). The letters of the project's logo
// ("PSPH", examples/logo_into_solvent/logo.png, drawn by make_logo.py) fall one after another into a pool of
// solvent over absorbent paper; their pigment diffuses into the solvent (curvature-based Fick, Eq. 8) and the
// paper takes up what reaches it. The scene is scenes::logo_into_solvent (shared/scenes/logo.hpp),
// the one tests/scenes/logo_test.cpp checks.
//
//   logo_into_solvent [--spacing m] [--duration s] [--fps n] [--out folder] [--threads n] [--full]
// Defaults: spacing 1.2 mm (7.0k solvent, 1.6k paint, 8.5k paper and wall particles), 1.2 s, 30 fps,
// out/logo_into_solvent. --full: spacing 0.7 mm (about the paper's 9,006 paint, 37,180 solvent and 23,028
// paper particles), 2 s.
//
// Writes into the output folder:
//   side_NNNN.png   side view per frame (looking along -z): pigment by Kubelka-Munk, the solvent as grey
//   paper_NNNN.png  the paper from above (pigment it took up), one pixel per map cell drawn as a 6 x 6 block,
//                   every 10th frame and the last
//   paper_lit.png   the paper at the end, lit (render/lit.hpp), 1024 pixels wide: the same pigment map enlarged
//                   bilinearly onto a cold-press paper texture, Kubelka-Munk over the sheet's albedo, the binder
//                   residue standing on the grain; the pool's solvent is left out (seen through, clear)
//   summary.json    particle counts, wall time per frame by stage, solver statistics, conservation errors
//
// The README animation and still (not part of the build or the tests; ffmpeg is the Debian package):
//   examples/logo_into_solvent/make_animation.sh out/logo_into_solvent docs/images
// which makes the GIF with
//   ffmpeg -framerate 15 -i side_%04d.png -vf "scale=iw*2:ih*2:flags=neighbor,split[a][b];
//          [a]palettegen=max_colors=96:stats_mode=full[p];[b][p]paletteuse=dither=bayer:bayer_scale=3"
//          -loop 0 docs/images/logo_into_solvent.gif
// and the still by stacking the last side view over the last paper image.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <paintsph/io/png.hpp>
#include <paintsph/render/lit.hpp>
#include "scenes/logo.hpp"
#include "scenes/painting.hpp"

#include "example_cli.hpp"

#ifndef PAINTSPH_LOGO_MASK
#define PAINTSPH_LOGO_MASK "examples/logo_into_solvent/logo.png"
#endif

namespace ps = paintsph;
using ps::real;
using ps::vec3;

namespace {

// Each map cell becomes a square of `scale` pixels.
ps::image upscale(const ps::image& in, std::size_t scale) {
  ps::image out(in.width() * scale, in.height() * scale);
  for (std::size_t y = 0; y < out.height(); ++y)
    for (std::size_t x = 0; x < out.width(); ++x) out.at(x, y) = in.at(x / scale, y / scale);
  return out;
}

// The paper under the pool at the end, lit, `width` pixels across (see the file comment). The map has one cell
// per particle spacing (absorption.map_cell = 0) and receives its deposits by cloud-in-cell, so it is a smooth
// field sampled at the spacing: enlarging it bilinearly shows that field rather than its cells as blocks. Nothing
// finer than a map cell is invented. Sets `ms` to the render time.
template <class Sim>
ps::image lit_paper(const Sim& sim, const ps::render::km_settings& km, std::size_t width, double& ms) {
  const auto t0 = std::chrono::steady_clock::now();
  const ps::splat::map2 pigment = ps::scenes::paper_pigment(sim);
  const auto pw = static_cast<std::size_t>(pigment.width()), ph = static_cast<std::size_t>(pigment.height());
  const std::size_t w = width, h = std::max<std::size_t>(
                                   1, static_cast<std::size_t>(std::lround(static_cast<double>(w * ph) / static_cast<double>(pw))));
  const real pixel = pigment.spacing() * static_cast<real>(pw) / static_cast<real>(w);
  const std::vector<real> amount = ps::render::resample_bilinear(pigment.values(), pw, ph, pigment.components(), w, h);
  std::vector<real> residue(pw * ph, real(0));
  const auto& pm = sim.absorption_policy().map();
  if (pm.valid() && pm.residue().size() == residue.size()) std::copy(pm.residue().begin(), pm.residue().end(), residue.begin());
  const std::vector<real> standing = ps::render::resample_bilinear(residue, pw, ph, 1, w, h);

  ps::render::paper_settings sheet;  // cold-press watercolor paper: 1 mm grain, 60 um of relief
  sheet.width = w;
  sheet.height = h;
  sheet.pixel_size = pixel;
  sheet.kind = ps::render::paper_kind::cold_press;
  sheet.relief = real(6e-5);
  sheet.grain_size = real(1e-3);
  sheet.roughness = real(0.6);
  sheet.albedo = km.paper;
  sheet.albedo_variation = real(0.05);
  const ps::render::paper_surface paper = ps::render::paper_texture(sheet);
  ps::render::km_input in;
  in.width = w;
  in.height = h;
  in.layers.push_back(amount);
  in.paper_map = paper.albedo;
  const std::vector<real> colour = ps::render::kubelka_munk_reflectance(in, km);
  const std::vector<real> surface = ps::render::paint_surface(paper.heights, standing);
  ps::render::lit_settings ls;  // a dry, matte stain, lit from the upper left at 30 degrees to rake the grain
  ls.pixel_size = pixel;
  ls.to_light = vec3(-1, -1, real(0.82));
  ps::image img = ps::render::lit_image({w, h, surface, colour, {}}, ls);
  ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return img;
}

// Share of pixels that differ from the background colour of the corner pixel (0 = blank).
double coverage(const ps::image& img) {
  const ps::rgba8 bg = img.at(0, 0);
  std::size_t n = 0;
  for (const auto& p : img.pixels()) n += (std::abs(p.r - bg.r) + std::abs(p.g - bg.g) + std::abs(p.b - bg.b) > 12) ? 1 : 0;
  return static_cast<double>(n) / static_cast<double>(std::max<std::size_t>(img.pixels().size(), 1));
}

}  // namespace

int main(int argc, char** argv) {
  const example::session run = example::start(
      argc, argv, "logo_into_solvent",
      {.spacing = 1.2e-3, .duration = 1.2, .fps = 30, .out = "out/logo_into_solvent", .full_spacing = 0.7e-3, .full_duration = 2.0});
  const example::options& o = run.opts;
  try {
    std::filesystem::create_directories(o.out);
    ps::scenes::logo_into_solvent scene;
    scene.mask = PAINTSPH_LOGO_MASK;
    scene.spacing = static_cast<real>(o.spacing);
    example::stage_clock clock;
    const auto t_setup = std::chrono::steady_clock::now();
    ps::simulation_builder<ps::scenes::logo_policies> builder;
    scene.configure(builder);
    auto sim = builder.build();
    const double setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_setup).count();

    const auto& bnd = sim.boundary();
    std::size_t paper_n = 0;
    for (std::size_t q = 0; q < bnd.size(); ++q) paper_n += bnd.kinds[q] == ps::boundary_kind::paper ? 1 : 0;
    std::size_t solvent_n = 0;
    for (const auto m : sim.particles().materials()) solvent_n += m == 0 ? 1 : 0;
    fmt::print("logo_into_solvent: {} letters, {} paint particles, {} solvent, {} paper + {} wall particles, spacing {:.2f} mm, {:.2f} s\n",
               scene.letters.size(), scene.paint_particles(), solvent_n, paper_n, bnd.size() - paper_n, o.spacing * 1e3, o.duration);

    ps::scenes::painting_totals expected = ps::scenes::measure_totals(sim);
    const real s = scene.spacing, w = static_cast<real>(scene.wall_layers) * s;
    ps::scenes::side_view_settings view;
    view.lo = vec3(-w - s, -static_cast<real>(scene.paper_layers) * s - s, 0);  // z: cut away the front wall
    real top = scene.wall_height;
    for (const auto& l : scene.letters)
      for (const vec3& p : l.positions) top = std::max(top, p.y());
    view.hi = vec3(scene.width() + w + s, top + 2 * s, scene.depth());
    view.pixel = real(2.5e-4);
    view.support = sim.settings().support();
    view.pigments = scene.km_pigments();
    view.full_liquid = scene.depth();
    // A letter seen through its whole thickness is a KM layer of thickness ~2.
    view.thickness_scale = real(2) / (scene.binder().rest_density * scene.concentration * scene.letter_thickness);
    ps::render::km_settings paper_km;
    paper_km.pigments = scene.km_pigments();
    // A tenth of one particle layer's pigment settled on a cell is a KM layer of thickness ~1.
    paper_km.thickness_scale = real(10) / (scene.binder().rest_density * scene.concentration * s);
    double lit_ms = 0;

    const auto frames = static_cast<std::size_t>(std::ceil(o.duration * o.fps - 1e-9));
    example::solver_totals solver;
    double max_pigment_error = 0, max_liquid_error = 0, side_coverage = 0, paper_coverage = 0;
    std::size_t flagged_frames = 0;
    const auto t0 = std::chrono::steady_clock::now();
    ps::scenes::conservation_error last_error;
    for (std::size_t f = 1; f <= frames; ++f) {
      const auto tf = std::chrono::steady_clock::now();
      clock.time("emit", [&] { scene.release(sim, &expected); });
      ps::step_report r;
      clock.time("simulation", [&] { r = sim.advance(static_cast<real>(1.0 / o.fps)); });
      solver.add(r);
      flagged_frames += r.any_flag() ? 1 : 0;
      clock.time("conservation", [&] {
        last_error = ps::scenes::compare_totals(ps::scenes::measure_totals(sim), expected);
        max_pigment_error = std::max(max_pigment_error, last_error.pigment);
        max_liquid_error = std::max(max_liquid_error, last_error.liquid_volume);
      });
      ps::image side, paper;
      const bool paper_frame = f % 10 == 0 || f == frames;
      clock.time("render", [&] {
        side = ps::scenes::side_view(sim, view);
        if (paper_frame) paper = upscale(ps::scenes::render_painting(ps::scenes::paper_pigment(sim), paper_km), 6);
      });
      clock.time("output", [&] {
        ps::io::write_png(o.out / fmt::format("side_{:04d}.png", f), side);
        if (paper_frame) ps::io::write_png(o.out / fmt::format("paper_{:04d}.png", f), paper);
      });
      if (f == frames) {
        ps::image lit;
        clock.time("lit render", [&] { lit = lit_paper(sim, paper_km, 1024, lit_ms); });
        clock.time("output", [&] { ps::io::write_png(o.out / "paper_lit.png", lit); });
        side_coverage = coverage(side);
        paper_coverage = coverage(paper);
      }
      const auto now = std::chrono::steady_clock::now();
      example::progress(f, frames, static_cast<double>(sim.time()), r, std::chrono::duration<double, std::milli>(now - tf).count(),
                        std::chrono::duration<double>(now - t0).count(), sim.particles().size());
    }
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    // Pigment carried by solvent particles and taken up by the paper, as shares of all pigment.
    const auto& fl = sim.particles();
    double in_solvent = 0, in_paint = 0;
    for (std::size_t i = 0; i < fl.size(); ++i) {
      double c = 0;
      for (const real v : fl.concentration(i)) c += static_cast<double>(v);
      (fl.materials()[i] == 0 ? in_solvent : in_paint) += static_cast<double>(fl.masses()[i]) * c;
    }
    double on_paper = 0;
    const auto& pm = sim.absorption_policy().map();
    if (pm.valid())
      for (std::size_t q = 0; q < pm.pigment_count(); ++q) on_paper += pm.total_pigment(q);
    double all_pigment = 0;
    for (const double v : expected.pigment) all_pigment += v;
    const auto& ab = sim.absorption_policy().statistics();

    nlohmann::json j;
    j["scene"] = "logo_into_solvent (Lee et al. 2013, Figure 8)";
    j["spacing_m"] = o.spacing;
    j["duration_s"] = o.duration;
    j["fps"] = o.fps;
    j["frames"] = frames;
    j["full"] = o.full;
    j["threads"] = o.threads;
    j["particles"] = {
        {"letters", scene.letters.size()}, {"paint", scene.paint_particles()}, {"solvent_initial", solvent_n}, {"paper", paper_n},
        {"wall", bnd.size() - paper_n},    {"fluid_final", fl.size()},         {"absorbed", ab.absorbed}};
    j["wall_time_s"] = {{"setup", setup_s}, {"run", wall_s}};
    j["wall_time_per_frame_s"] = clock.per_frame(frames);
    j["solver"] = solver.to_json();
    j["flagged_frames"] = flagged_frames;
    j["diffusion_subcycles"] = sim.diffusion_policy().total_subcycles();
    j["conservation"] = {{"pigment_max_relative_error", max_pigment_error},
                         {"liquid_volume_max_relative_error", max_liquid_error},
                         {"pigment_final_relative_error", last_error.pigment},
                         {"liquid_volume_final_relative_error", last_error.liquid_volume}};
    j["pigment_share"] = {{"solvent", in_solvent / all_pigment}, {"paint", in_paint / all_pigment}, {"paper", on_paper / all_pigment}};
    j["absorption"] = {{"absorbed_volume_m3", ab.absorbed_volume}, {"deposited_pigment_kg", ab.deposited_pigment}};
    j["lit_render_ms"] = lit_ms;
    j["image_coverage"] = {{"side", side_coverage}, {"paper", paper_coverage}};
    example::write_summary(o.out / "summary.json", j);
    fmt::print(
        "pigment: {:.1f}% in solvent, {:.1f}% in paint, {:.2f}% on paper; conservation (max relative error): pigment {:.2e}, liquid "
        "{:.2e}\n",
        100 * in_solvent / all_pigment, 100 * in_paint / all_pigment, 100 * on_paper / all_pigment, max_pigment_error, max_liquid_error);
    fmt::print("lit paper (paper_lit.png, 1024 px): {:.0f} ms with its paper texture\n", lit_ms);
    fmt::print("{} frames in {:.1f} s ({:.2f} s per frame); {} flagged frames; wrote {}\n", frames, wall_s,
               wall_s / static_cast<double>(frames), flagged_frames, (o.out / "summary.json").string());
    return flagged_frames == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "logo_into_solvent: {}\n", e.what());
    return 1;
  }
}
