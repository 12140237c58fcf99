// A watercolor drop on absorbent paper beside an acrylic drop on canvas (Lee et al. 2013, §4.3 and Fig. 7
// vs Fig. 6): the paper drinks the watercolor and keeps a thin, flat stain; the canvas barely absorbs and
// the acrylic stands as a thick blob. Writes the paper pigment map and the standing-layer height as a PNG.
// Surface tension (surface_tension::akinci, each material's gamma in N/m) holds both drops round: they spread
// only as the sheet absorbs and the paper's adhesion wets it, not by slumping like a dam break. The viscosity
// is implicit: the explicit central operator's limit 0.015 h^2/nu is 29 us for the acrylic at 0.7 mm (681
// sub-steps per 20 ms frame, against about 90 with viscosity::implicit).
//
//   drop_on_paper [--out DIR] [--time SECONDS]      (default out/drop_on_paper/, 0.4 s)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <paintsph/output.hpp>

namespace ps = paintsph;
using ps::real;
using ps::vec3;

using sim_type = ps::basic_simulation<
    ps::policies<ps::neighbor::uniform_grid, ps::pressure::pcisph, ps::viscosity::implicit, ps::elasticity::none, ps::diffusion::none,
                 ps::absorption::lucas_washburn, ps::kernels::cubic_spline, ps::surface_tension::akinci>>;

int main(int argc, char** argv) {
  std::filesystem::path out = "out/drop_on_paper";
  real duration = real(0.4);
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--out" && a + 1 < argc) {
      out = argv[++a];
    } else if (arg == "--time" && a + 1 < argc) {
      duration = static_cast<real>(std::atof(argv[++a]));
    } else {
      fmt::print("usage: drop_on_paper [--out DIR] [--time SECONDS]\n");
      return arg == "--help" ? 0 : 2;
    }
  }
  if (!(duration > 0)) duration = real(0.4);

  const real s = real(7e-4);  // particle spacing, m

  // Watercolor: water with a blue pigment (pigment 0), fully absorbable.
  ps::fluid_material watercolor;
  watercolor.name = "watercolor";
  watercolor.kinematic_viscosity = real(1e-5);  // raised tenfold over water's to damp the impact
  watercolor.dynamic_viscosity = real(1e-3);    // water's, for absorption
  watercolor.surface_tension = real(0.0728);
  watercolor.absorbable_fraction = real(0.95);  // a little gum arabic stays on the sheet
  watercolor.concentrations = {real(0.2), real(0)};
  // Acrylic: a viscous binder with a red pigment (pigment 1); only half its volume can soak in.
  ps::fluid_material acrylic;
  acrylic.name = "acrylic";
  acrylic.kinematic_viscosity = real(1e-3);
  acrylic.dynamic_viscosity = real(0.5);
  acrylic.surface_tension = real(0.028);  // the paper's Table 1 binder
  acrylic.absorbable_fraction = real(0.5);
  acrylic.concentrations = {real(0), real(0.2)};

  // Watercolor paper, with a cold-press grain: absorbency multipliers in [0.4, 1.6] on 1.5 mm cells.
  // The sheet is scaled thick (1.5 cm at porosity 0.5) so that its pores hold the whole drop.
  ps::paper_material paper;
  paper.name = "watercolor paper";
  paper.capillary_radius = real(1e-5);
  paper.porosity = real(0.5);
  paper.thickness = real(0.015);
  paper.absorbency_columns = 16;
  paper.absorbency_cell = real(1.5e-3);
  std::mt19937 rng(7);
  std::uniform_real_distribution<real> grain(real(0.4), real(1.6));
  for (int k = 0; k < 16 * 16; ++k) paper.absorbency.push_back(grain(rng));
  // Primed canvas: capillaries 100x narrower.
  ps::paper_material canvas = paper;
  canvas.name = "canvas";
  canvas.capillary_radius = real(1e-7);
  canvas.absorbency.clear();

  const real r = real(0.0055), half = real(0.018), gap = real(0.002);
  ps::absorption::lucas_washburn::settings_type absorption;
  absorption.map_cell = real(1e-3);                    // map cells a little wider than the spacing smooth out the particle lattice
  ps::surface_tension::akinci::settings_type tension;  // gamma from the materials; the paper and canvas wet (adhesion 1)
  tension.paper_adhesion = 1;
  ps::simulation_settings settings;
  settings.spacing = s;
  settings.max_dt = real(1e-3);
  auto sim = ps::simulation_builder<sim_type::policies_type>{}
                 .settings(settings)
                 .absorption(absorption)
                 .surface_tension(tension)
                 .add_paper(paper, ps::shapes::box(vec3(-2 * half - gap, -3 * s, -half), vec3(-gap, 0, half)))
                 .add_paper(canvas, ps::shapes::box(vec3(gap, -3 * s, -half), vec3(2 * half + gap, 0, half)))
                 .add_fluid(watercolor, ps::shapes::sphere(vec3(-half - gap, r + real(0.002), 0), r), vec3(0, real(-0.3), 0))
                 .add_fluid(acrylic, ps::shapes::sphere(vec3(half + gap, r + real(0.002), 0), r), vec3(0, real(-0.3), 0))
                 .build();
  const std::size_t n0 = sim.particles().size();
  fmt::print("drop_on_paper: {} liquid particles, {} paper particles, spacing {:.2f} mm, {:.2f} s simulated\n", n0, sim.boundary().size(),
             s * 1e3, duration);

  const auto t0 = std::chrono::steady_clock::now();
  const real frame = real(0.02);
  for (int f = 0; sim.time() < duration - real(1e-6); ++f) {
    const ps::step_report rep = sim.advance(frame);
    const auto& st = sim.absorption_policy().statistics();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    fmt::print("  t = {:.2f} s  {:4} sub-steps  {:5} liquid particles left  {:5} absorbed  {:4} in contact  ({:.1f} s){}\n", sim.time(),
               rep.substeps, sim.particles().size(), st.absorbed, st.contacts, wall, rep.any_flag() ? "  [flags]" : "");
  }

  // Shape of what still stands on each sheet: height of the top particle and the footprint radius of the layer
  // touching the sheet, about the drop's vertical axis.
  for (const std::uint16_t mat : {std::uint16_t{0}, std::uint16_t{1}}) {
    const auto& pl = sim.particles();
    double cx = 0, cz = 0, top = 0, foot = 0;
    std::size_t cnt = 0;
    for (std::size_t i = 0; i < pl.size(); ++i)
      if (pl.materials()[i] == mat && pl.positions()[i].y() >= 0) {
        cx += static_cast<double>(pl.positions()[i].x());
        cz += static_cast<double>(pl.positions()[i].z());
        ++cnt;
      }
    if (cnt == 0) continue;
    cx /= static_cast<double>(cnt);
    cz /= static_cast<double>(cnt);
    for (std::size_t i = 0; i < pl.size(); ++i) {
      const vec3 p = pl.positions()[i];
      if (pl.materials()[i] != mat || p.y() < 0) continue;
      top = std::max(top, static_cast<double>(p.y() + s / 2));
      if (p.y() < real(1.5) * s)
        foot = std::max(foot, std::hypot(static_cast<double>(p.x()) - cx, static_cast<double>(p.z()) - cz) + s / 2);
    }
    fmt::print("{} drop: {} particles standing, height {:.2f} mm, footprint radius {:.2f} mm\n", sim.materials()[mat].name, cnt, top * 1e3,
               foot * 1e3);
  }

  // Pigment on the sheet: what the map holds plus what the standing liquid still carries, and the standing
  // height: binder residue plus the liquid still on the sheet. A copy of the map takes the standing liquid
  // with the same cloud-in-cell deposits the policy uses.
  ps::absorption::paper_map view = sim.absorption_policy().map();
  const auto& fl = sim.particles();
  for (std::size_t i = 0; i < fl.size(); ++i) {
    const vec3 x = fl.positions()[i];
    if (x.y() < view.spec().surface_y - real(0.005)) continue;  // fell off the sheet
    const double m = static_cast<double>(fl.masses()[i]);
    for (std::size_t q = 0; q < view.pigment_count(); ++q)
      view.deposit_pigment(x.x(), x.z(), q, m * static_cast<double>(fl.concentration(i)[q]));
    view.deposit_residue(x.x(), x.z(), m / static_cast<double>(sim.materials()[fl.materials()[i]].rest_density));
  }
  const auto& map = view;
  const std::size_t cells = map.cell_count(), k = map.pigment_count();
  std::vector<double> pig(cells * 2, 0.0), height(cells, 0.0);
  for (std::size_t c = 0; c < cells; ++c) {
    for (std::size_t q = 0; q < std::min<std::size_t>(k, 2); ++q) pig[c * 2 + q] = static_cast<double>(map.pigment()[c * k + q]);
    height[c] = static_cast<double>(map.residue()[c]);
  }
  double pig_max = 0, h_max = 0, h_paper = 0, h_canvas = 0;
  for (std::size_t c = 0; c < cells; ++c) {
    pig_max = std::max({pig_max, pig[c * 2], pig[c * 2 + 1]});
    h_max = std::max(h_max, height[c]);
  }
  // Image: left half of the top panel = pigment (blue watercolor, red acrylic) on white paper,
  // bottom panel = standing height (residue + liquid) as a colour map.
  const int px = 8, w = map.columns(), hgt = map.rows();
  ps::image img(static_cast<std::size_t>(w * px), static_cast<std::size_t>(2 * hgt * px + px), ps::rgba8{255, 255, 255, 255});
  for (int iv = 0; iv < hgt; ++iv)
    for (int iu = 0; iu < w; ++iu) {
      const std::size_t c = map.index(iu, iv);
      const double blue = std::min(1.0, pig[c * 2] / pig_max * 1.4), red = std::min(1.0, pig[c * 2 + 1] / pig_max * 1.4);
      const auto ch = [](double v) { return static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(v, 0.0, 1.0))); };
      const ps::rgba8 top{ch(1 - 0.9 * blue), ch(1 - 0.7 * blue - 0.8 * red), ch(1 - 0.2 * blue - 0.9 * red), 255};
      const ps::rgba8 bottom = ps::colormap(height[c] / h_max);
      const bool left = map.spec().origin.x() + (static_cast<real>(iu) + real(0.5)) * map.cell_size() < 0;
      (left ? h_paper : h_canvas) = std::max(left ? h_paper : h_canvas, height[c]);
      for (int dy = 0; dy < px; ++dy)
        for (int dx = 0; dx < px; ++dx) {
          const auto x = static_cast<std::size_t>(iu * px + dx);
          img.at(x, static_cast<std::size_t>((hgt - 1 - iv) * px + dy)) = top;
          img.at(x, static_cast<std::size_t>((2 * hgt - iv) * px + dy)) = bottom;
        }
    }
  const std::filesystem::path png = out / "drop_on_paper.png";
  ps::io::write_png(png, img);
  const auto& st = sim.absorption_policy().statistics();
  fmt::print("absorbed {} of {} particles ({:.1f} mm^3 of liquid soaked in, {:.2f} mm^3 of binder residue)\n", st.absorbed, n0,
             st.absorbed_volume * 1e9, st.residue_volume * 1e9);
  fmt::print("tallest standing layer: {:.2f} mm on paper (watercolor), {:.2f} mm on canvas (acrylic)\n", h_paper * 1e3, h_canvas * 1e3);
  fmt::print("top: pigment (blue watercolor, red acrylic); bottom: standing height, 0 .. {:.2f} mm\n", h_max * 1e3);
  fmt::print("wrote {}\n", png.string());
  return 0;
}
