// flower: the watercolor flower of Lee et al. 2013, Figure 7 (shared/scenes/flower.hpp).
//
// Petals, centre and leaves of pigmented watercolor binder come from flower_mask.png (made by
// make_flower.py). The flower head is dropped onto a wash of clear solvent laid first (wet-in-wet: its
// pigment bleeds into the wash), the leaves onto dry paper (crisp edges). The paper drinks both liquids and
// keeps the pigment: a thin, flat stain. Writes Kubelka-Munk images of the paper seen from above
// (flower.png at the end, flower_<t>.png every 0.5 s), the same lit on cold-press paper, 1024 pixels wide
// (flower_lit.png, flower_lit_<t>.png; render/lit.hpp), and summary.json: particle counts, wall time per
// frame by stage, solver statistics, conservation errors and standing heights.
//
//   flower [--spacing m] [--duration s] [--fps n] [--out folder] [--threads n] [--full]
//          (default 0.35 mm over a 4 cm flower, 2 s, 10 fps, out/flower; --full: 0.25 mm over 6 cm, 1.5 s:
//          about 21k liquid and 235k paper particles, several minutes)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <paintsph/output.hpp>
#include "scenes/flower.hpp"
#include "scenes/painting.hpp"

#include "example_cli.hpp"

namespace ps = paintsph;
using ps::real;

namespace {

// Display filter: a 1-2-1 binomial blur of every pigment component (one cell = one particle column), so the
// particle lattice does not print as a checkerboard. Amounts are conserved (edges reflect); the accounting
// uses the unfiltered maps.
ps::splat::map2 soften(const ps::splat::map2& in) {
  ps::splat::map2 tmp = in, out = in;
  const int w = in.width(), h = in.height();
  const std::size_t k = in.components();
  const auto pass = [&](const ps::splat::map2& src, ps::splat::map2& dst, int du, int dv) {
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        const int u0 = std::clamp(u - du, 0, w - 1), v0 = std::clamp(v - dv, 0, h - 1);
        const int u1 = std::clamp(u + du, 0, w - 1), v1 = std::clamp(v + dv, 0, h - 1);
        for (std::size_t q = 0; q < k; ++q)
          dst.at(u, v, q) = real(0.25) * src.at(u0, v0, q) + real(0.5) * src.at(u, v, q) + real(0.25) * src.at(u1, v1, q);
      }
  };
  pass(in, tmp, 1, 0);
  pass(tmp, out, 0, 1);
  return out;
}

// Bilinear enlargement by an integer factor f, so a map of one pixel per particle column is viewable.
ps::image enlarge(const ps::image& in, std::size_t f) {
  ps::image out(in.width() * f, in.height() * f);
  const auto ch = [](const ps::rgba8& p, int c) { return c == 0 ? p.r : c == 1 ? p.g : p.b; };
  for (std::size_t y = 0; y < out.height(); ++y)
    for (std::size_t x = 0; x < out.width(); ++x) {
      const double fx = std::clamp((static_cast<double>(x) + 0.5) / static_cast<double>(f) - 0.5, 0.0, static_cast<double>(in.width() - 1));
      const double fy =
          std::clamp((static_cast<double>(y) + 0.5) / static_cast<double>(f) - 0.5, 0.0, static_cast<double>(in.height() - 1));
      const auto x0 = static_cast<std::size_t>(fx), y0 = static_cast<std::size_t>(fy);
      const std::size_t x1 = std::min(x0 + 1, in.width() - 1), y1 = std::min(y0 + 1, in.height() - 1);
      const double ax = fx - static_cast<double>(x0), ay = fy - static_cast<double>(y0);
      std::uint8_t c[3];
      for (int q = 0; q < 3; ++q) {
        const double top = (1 - ax) * ch(in.at(x0, y0), q) + ax * ch(in.at(x1, y0), q);
        const double bottom = (1 - ax) * ch(in.at(x0, y1), q) + ax * ch(in.at(x1, y1), q);
        c[q] = static_cast<std::uint8_t>(std::lround((1 - ay) * top + ay * bottom));
      }
      out.at(x, y) = ps::rgba8{c[0], c[1], c[2], 255};
    }
  return out;
}

// The lit view, `width` pixels across: the softened maps enlarged bilinearly onto a cold-press paper texture, the
// pigment composited by Kubelka-Munk over the paper's albedo, the standing liquid (and binder residue) laid on the
// grain, glossy only where liquid still stands, lit from the upper left at 30 degrees to rake the grain.
// Display only, like soften(): the pigment settles into the paper's hollows (granulation, +-35% of the amount from
// the highest to the lowest grain), which the simulation, on one map cell per particle column, cannot resolve.
ps::image lit_painting(const ps::splat::map2& pigment, const ps::splat::map2& height, const ps::render::km_settings& km, real spacing,
                       std::size_t width, double& ms) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t w = width,
                    h = std::max<std::size_t>(
                        1, static_cast<std::size_t>(std::lround(static_cast<double>(width) * pigment.height() / pigment.width())));
  const real pixel = pigment.spacing() * static_cast<real>(pigment.width()) / static_cast<real>(w);
  const auto pw = static_cast<std::size_t>(pigment.width()), ph = static_cast<std::size_t>(pigment.height());
  std::vector<real> amount = ps::render::resample_bilinear(pigment.values(), pw, ph, pigment.components(), w, h);
  const std::vector<real> standing = ps::render::resample_bilinear(height.values(), pw, ph, 1, w, h);

  ps::render::paper_settings ps_;  // cold-press watercolor paper: 1 mm grain, 80 um of relief
  ps_.width = w;
  ps_.height = h;
  ps_.pixel_size = pixel;
  ps_.kind = ps::render::paper_kind::cold_press;
  ps_.relief = real(8e-5);
  ps_.grain_size = real(1e-3);
  ps_.roughness = real(0.6);
  ps_.albedo = km.paper;
  ps_.albedo_variation = real(0.05);
  const ps::render::paper_surface paper = ps::render::paper_texture(ps_);
  const std::size_t k = pigment.components();
  for (std::size_t p = 0; p < w * h; ++p) {
    const real settle = std::max(real(0), 1 + real(0.35) * (1 - 2 * paper.heights[p] / ps_.relief));
    for (std::size_t q = 0; q < k; ++q) amount[p * k + q] *= settle;
  }
  ps::render::km_input in;
  in.width = w;
  in.height = h;
  in.layers.push_back(amount);
  in.paper_map = paper.albedo;
  const std::vector<real> colour = ps::render::kubelka_munk_reflectance(in, km);
  const std::vector<real> surface = ps::render::paint_surface(paper.heights, standing);
  // Binder residue (about 0.1 spacing) is matte; a standing layer of liquid (a spacing) is wet and glossy.
  std::vector<real> gloss(w * h);
  for (std::size_t p = 0; p < gloss.size(); ++p)
    gloss[p] = std::clamp((standing[p] - real(0.3) * spacing) / (real(0.5) * spacing), real(0), real(1));
  ps::render::lit_settings ls;
  ls.pixel_size = pixel;
  ls.to_light = ps::vec3(-1, -1, real(0.82));  // 30 degrees up
  ls.shininess = 40;
  ls.specular = real(0.5);
  ps::image img = ps::render::lit_image({w, h, surface, colour, gloss}, ls);
  ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return img;
}

struct height_stats {
  double max = 0, mean_painted = 0;  // m
  std::size_t painted = 0;           // cells with pigment
};

height_stats heights(const ps::splat::map2& height, const ps::splat::map2& pigment) {
  height_stats h;
  const std::size_t k = pigment.components();
  double sum = 0;
  for (std::size_t c = 0; c < height.node_count(); ++c) {
    const double v = static_cast<double>(height.values()[c]);
    h.max = std::max(h.max, v);
    double p = 0;
    for (std::size_t q = 0; q < k; ++q) p += static_cast<double>(pigment.values()[c * k + q]);
    if (p > 0) {
      ++h.painted;
      sum += v;
    }
  }
  h.mean_painted = h.painted > 0 ? sum / static_cast<double>(h.painted) : 0.0;
  return h;
}

}  // namespace

int main(int argc, char** argv) {
  const example::session run =
      example::start(argc, argv, "flower",
                     {.spacing = 3.5e-4, .duration = 2, .fps = 10, .out = "out/flower", .full_spacing = 2.5e-4, .full_duration = 1.5});
  const example::options& o = run.opts;

  ps::scenes::flower scene;
  scene.mask = std::filesystem::path(PAINTSPH_FLOWER_EXAMPLE_DIR) / "flower_mask.png";
  scene.spacing = static_cast<real>(o.spacing);
  if (o.full) {
    scene.size = real(0.06);
    scene.margin = real(0.005);
  }
  using sim_type = ps::basic_simulation<ps::scenes::flower::policies_type>;
  sim_type sim = [&] {
    ps::simulation_builder<ps::scenes::flower::policies_type> b;
    scene.configure(b);
    return b.build();
  }();

  std::size_t wash = 0, paint = 0;
  for (const auto m : sim.particles().materials()) (m == 0 ? wash : paint) += 1;
  const std::size_t fluid0 = sim.particles().size(), paper = sim.boundary().size();
  fmt::print("flower: {} solvent (wash) + {} binder (paint) particles, {} paper particles, spacing {:.3f} mm, {:.0f} mm sheet, {:.2f} s\n",
             wash, paint, paper, o.spacing * 1e3, static_cast<double>(scene.size + 2 * scene.margin) * 1e3, o.duration);

  const ps::scenes::painting_totals initial = ps::scenes::measure_totals(sim);
  const ps::scenes::painting_view view = ps::scenes::view_of_paper(sim);
  const ps::render::km_settings km = scene.km_settings();
  const std::size_t zoom = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(480.0 / view.grid.columns)));
  std::filesystem::create_directories(o.out);

  example::stage_clock clock;
  example::solver_totals solver;
  const std::size_t frames = static_cast<std::size_t>(std::max(1.0, std::round(o.duration * o.fps)));
  const real frame_dt = static_cast<real>(o.duration / static_cast<double>(frames));
  const std::size_t snapshot_every = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(0.5 / static_cast<double>(frame_dt))));
  ps::scenes::conservation_error worst;
  std::vector<std::string> written;
  const auto t0 = std::chrono::steady_clock::now();
  ps::splat::map2 pig, hgt;
  double lit_ms = 0;
  for (std::size_t f = 1; f <= frames; ++f) {
    ps::step_report r;
    const auto f0 = std::chrono::steady_clock::now();
    clock.time("simulation", [&] { r = sim.advance(frame_dt); });
    const double frame_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - f0).count();
    solver.add(r);
    clock.time("accounting", [&] { worst.keep_worst(ps::scenes::compare_totals(ps::scenes::measure_totals(sim), initial)); });
    if (f % snapshot_every == 0 || f == frames) {
      clock.time("render", [&] {
        pig = ps::scenes::pigment_map(sim, view);
        hgt = ps::scenes::height_map(sim, view);
      });
      clock.time("output", [&] {
        const std::filesystem::path png = f == frames ? o.out / "flower.png" : o.out / fmt::format("flower_{:.2f}s.png", sim.time());
        ps::io::write_png(png, enlarge(ps::scenes::render_painting(soften(pig), km), zoom));
        written.push_back(png.filename().string());
      });
      ps::image lit;
      clock.time("lit render", [&] { lit = lit_painting(soften(pig), soften(hgt), km, scene.spacing, 1024, lit_ms); });
      clock.time("output", [&] {
        const std::filesystem::path png =
            f == frames ? o.out / "flower_lit.png" : o.out / fmt::format("flower_lit_{:.2f}s.png", sim.time());
        ps::io::write_png(png, lit);
        written.push_back(png.filename().string());
      });
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    example::progress(f, frames, sim.time(), r, frame_ms, elapsed, sim.particles().size());
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const auto final_err = ps::scenes::compare_totals(ps::scenes::measure_totals(sim), initial);
  const height_stats h = heights(hgt, pig);
  const auto& st = sim.absorption_policy().statistics();
  fmt::print("absorbed {} of {} particles; {} still standing; {:.1f} mm^3 soaked in, {:.2f} mm^3 binder residue\n", st.absorbed, fluid0,
             sim.particles().size(), st.absorbed_volume * 1e9, st.residue_volume * 1e9);
  fmt::print("standing height: max {:.3f} mm, mean over painted cells {:.4f} mm ({:.2f} spacings max)\n", h.max * 1e3, h.mean_painted * 1e3,
             h.max / o.spacing);
  fmt::print("conservation (relative, worst frame): pigment {:.2e}, liquid volume {:.2e}\n", worst.pigment, worst.liquid_volume);
  fmt::print("lit images (1024 px): {:.0f} ms for the last, with its paper texture\n", lit_ms);
  fmt::print("wall time {:.1f} s ({:.1f} s simulation){}\n", wall, clock.total("simulation"),
             solver.any_flag ? "; some step flags were set" : "");

  nlohmann::json j;
  j["scene"] = "flower (Lee et al. 2013, Figure 7)";
  j["spacing_m"] = o.spacing;
  j["duration_s"] = o.duration;
  j["frames"] = frames;
  j["full"] = o.full;
  j["particles"] = {
      {"solvent", wash}, {"binder", paint}, {"paper", paper}, {"fluid_left", sim.particles().size()}, {"absorbed", st.absorbed}};
  j["wall_time_s"] = wall;
  j["wall_time_per_frame_s"] = clock.per_frame(frames);
  j["solver"] = solver.to_json();
  j["diffusion_subcycles"] = sim.diffusion_policy().total_subcycles();
  j["conservation"] = {{"pigment_relative_max", worst.pigment},
                       {"liquid_volume_relative_max", worst.liquid_volume},
                       {"pigment_relative_final", final_err.pigment},
                       {"liquid_volume_relative_final", final_err.liquid_volume}};
  j["standing_height_m"] = {{"max", h.max}, {"mean_painted", h.mean_painted}, {"painted_cells", h.painted}};
  j["absorbed_volume_m3"] = st.absorbed_volume;
  j["residue_volume_m3"] = st.residue_volume;
  j["images"] = written;
  j["lit_render_ms_last"] = lit_ms;
  clock.time("output", [&] { example::write_summary(o.out / "summary.json", j); });

  fmt::print("painting: {}\n", std::filesystem::absolute(o.out / "flower.png").lexically_normal().string());
  fmt::print("lit: {}\n", std::filesystem::absolute(o.out / "flower_lit.png").lexically_normal().string());
  if (solver.any_flag) fmt::print("warning: some step reports carried flags (see summary.json, solver.any_flag)\n");
  return 0;
}
