// A watercolor drop on absorbent paper beside an acrylic drop on canvas (Lee et al. 2013, §4.3 and Fig. 7
// vs Fig. 6): the paper drinks the watercolor and keeps a thin, flat stain; the canvas barely absorbs and
// the acrylic stands as a thick blob. Writes the paper pigment map and the standing-layer height as a PNG
// (drop_on_paper.png, one 8 x 8 block per map cell) and the same sheets lit (drop_on_paper_lit.png, 1024 px wide,
// render/lit.hpp; see lit_sheets()).
// Surface tension (surface_tension::akinci, each material's gamma in N/m) holds both drops round: they spread
// only as the sheet absorbs and the paper's adhesion wets it, not by slumping like a dam break. The viscosity
// is implicit: the explicit central operator's limit 0.015 h^2/nu is 29 us for the acrylic at 0.7 mm (681
// sub-steps per 20 ms frame, against about 90 with viscosity::implicit).
//
//   drop_on_paper [--out DIR] [--time SECONDS] [--threads N]   (default out/drop_on_paper/, 0.4 s, all cores)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <tbb/global_control.h>

#include <paintsph/output.hpp>

namespace ps = paintsph;
using ps::real;
using ps::vec3;

using sim_type = ps::basic_simulation<
    ps::policies<ps::neighbor::uniform_grid, ps::pressure::pcisph, ps::viscosity::implicit, ps::elasticity::none, ps::diffusion::none,
                 ps::absorption::lucas_washburn, ps::kernels::cubic_spline, ps::surface_tension::akinci>>;

namespace {

// The two sheets seen from above, lit, `width` pixels across the paper map (+x right, +z up, as drop_on_paper.png).
// What the paper took (the absorption map's pigment, kg/m^2, and binder residue, m, on its 1 mm cells) is enlarged
// bilinearly; the liquid still standing is splatted at the pixel size (paint_thickness() of m / rho0 for its height,
// raw sums of m c for its pigment), so the acrylic's surface is smooth rather than faceted by the map's cells. The
// sheets are a cold-press paper texture left of x = -gap and a woven canvas right of x = gap (a dark table between),
// the pigment composited by Kubelka-Munk over the sheet's albedo (ultramarine for the watercolor; an opaque red
// display paint for the acrylic, whose pigment is unnamed), the standing layer laid on the grain and glossy where it
// stands a spacing thick. Sets `ms` to the render time.
ps::image lit_sheets(const sim_type& sim, real gap, std::size_t width, double& ms) {
  const auto t0 = std::chrono::steady_clock::now();
  const ps::absorption::paper_map& map = sim.absorption_policy().map();
  const real s = sim.settings().spacing;
  const auto mw = static_cast<std::size_t>(map.columns()), mh = static_cast<std::size_t>(map.rows());
  const std::size_t k = map.pigment_count();
  std::vector<real> pig(mw * mh * 2, real(0)), residue(mw * mh, real(0));
  for (std::size_t r = 0; r < mh; ++r)  // image row r = map row mh - 1 - r: +z up
    for (std::size_t c = 0; c < mw; ++c) {
      const std::size_t cell = map.index(static_cast<int>(c), static_cast<int>(mh - 1 - r)), p = r * mw + c;
      for (std::size_t q = 0; q < std::min<std::size_t>(k, 2); ++q) pig[p * 2 + q] = map.pigment()[cell * k + q];
      residue[p] = map.residue()[cell];
    }
  const std::size_t w = width, h = std::max<std::size_t>(
                                   1, static_cast<std::size_t>(std::lround(static_cast<double>(w * mh) / static_cast<double>(mw))));
  const real pixel = map.cell_size() * static_cast<real>(mw) / static_cast<real>(w);
  std::vector<real> amount = ps::render::resample_bilinear(pig, mw, mh, 2, w, h);
  std::vector<real> standing = ps::render::resample_bilinear(residue, mw, mh, 1, w, h);

  // The standing liquid at the pixel size, on the plane of the pixel centres (u = +x, v = -z: row 0 is the far edge).
  ps::splat::plane_spec plane;
  plane.origin = vec3(map.origin().x() + real(0.5) * pixel, map.spec().surface_y,
                      map.origin().y() + static_cast<real>(mh) * map.cell_size() - real(0.5) * pixel);
  plane.v_axis = -vec3::UnitZ();
  plane.spacing = pixel;
  plane.dims = {static_cast<int>(w), static_cast<int>(h)};
  const ps::particle_set& f = sim.particles();
  std::vector<real> rest(f.size()), load(f.size() * 2, real(0));
  std::vector<std::uint8_t> skip(f.size(), 0);
  for (std::size_t i = 0; i < f.size(); ++i) {
    rest[i] = sim.materials()[f.materials()[i]].rest_density;
    skip[i] = f.positions()[i].y() < map.spec().surface_y - real(0.005) ? 1 : 0;  // fell off the sheet
    for (std::size_t q = 0; q < std::min<std::size_t>(f.pigment_count(), 2); ++q) load[i * 2 + q] = f.masses()[i] * f.concentration(i)[q];
  }
  ps::splat::splat_settings st;
  st.support = sim.settings().support();
  const ps::splat::map2 liquid = ps::render::paint_thickness({f.positions(), f.masses(), rest, 0, skip}, plane, st, real(0.5) * s);
  st.mode = ps::splat::normalization::raw;
  const ps::splat::map2 carried =
      ps::splat::splat_to_plane({f.positions(), {}, {}, 1, skip}, ps::splat::field_view::multi(load, 2), plane, st);
  for (std::size_t p = 0; p < w * h; ++p) {
    standing[p] += liquid.values()[p];
    for (std::size_t q = 0; q < 2; ++q) amount[p * 2 + q] += carried.values()[p * 2 + q];
  }

  ps::render::paper_settings ps_;  // cold-press watercolor paper: 1 mm grain, 60 um of relief
  ps_.width = w;
  ps_.height = h;
  ps_.pixel_size = pixel;
  ps_.relief = real(6e-5);
  ps_.grain_size = real(1e-3);
  ps_.roughness = real(0.6);
  const ps::render::paper_surface paper = ps::render::paper_texture(ps_);
  ps::render::paper_settings cs = ps_;  // primed cotton canvas: 0.8 mm threads, 0.1 mm of relief
  cs.kind = ps::render::paper_kind::canvas;
  cs.relief = real(1e-4);
  cs.grain_size = real(8e-4);
  cs.roughness = real(0.4);
  cs.albedo = {real(0.90), real(0.89), real(0.86)};
  cs.albedo_variation = real(0.12);
  const ps::render::paper_surface canvas = ps::render::paper_texture(cs);
  std::vector<real> sheet(w * h), albedo(w * h * 3);
  for (std::size_t p = 0; p < w * h; ++p) {
    const real x = map.origin().x() + (static_cast<real>(p % w) + real(0.5)) * pixel;
    const ps::render::paper_surface* src = x < -gap ? &paper : x > gap ? &canvas : nullptr;
    sheet[p] = src != nullptr ? src->heights[p] : real(0);
    for (std::size_t q = 0; q < 3; ++q) albedo[p * 3 + q] = src != nullptr ? src->albedo[p * 3 + q] : real(0.2);
  }
  ps::render::km_settings km;  // 1 kg/m^2 of pigment is a KM layer of thickness 3
  km.pigments = {ps::render::pigments::ultramarine(),
                 ps::render::km_from_appearance("opaque red", {real(0.62), real(0.05), real(0.04)}, {real(0.52), real(0.04), real(0.03)})};
  km.thickness_scale = 3;
  ps::render::km_input in;
  in.width = w;
  in.height = h;
  in.layers.push_back(amount);
  in.paper_map = albedo;
  const std::vector<real> colour = ps::render::kubelka_munk_reflectance(in, km);
  const std::vector<real> surface = ps::render::paint_surface(sheet, standing);
  std::vector<real> gloss(w * h);
  for (std::size_t p = 0; p < gloss.size(); ++p) gloss[p] = std::clamp(liquid.values()[p] / s, real(0), real(1));
  ps::render::lit_settings ls;  // the gallery light: upper left, 40 degrees up
  ls.pixel_size = pixel;
  ls.shininess = 40;
  ls.specular = real(0.5);
  ps::image img = ps::render::lit_image({w, h, surface, colour, gloss}, ls);
  ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return img;
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path out = "out/drop_on_paper";
  real duration = real(0.4);
  int threads = 0;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--out" && a + 1 < argc) {
      out = argv[++a];
    } else if (arg == "--time" && a + 1 < argc) {
      duration = static_cast<real>(std::atof(argv[++a]));
    } else if (arg == "--threads" && a + 1 < argc) {
      threads = std::atoi(argv[++a]);
    } else {
      fmt::print("usage: drop_on_paper [--out DIR] [--time SECONDS] [--threads N]\n");
      return arg == "--help" ? 0 : 2;
    }
  }
  if (!(duration > 0)) duration = real(0.4);
  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));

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
  double lit_ms = 0;
  const std::filesystem::path lit_png = out / "drop_on_paper_lit.png";
  ps::io::write_png(lit_png, lit_sheets(sim, gap, 1024, lit_ms));
  const auto& st = sim.absorption_policy().statistics();
  fmt::print("absorbed {} of {} particles ({:.1f} mm^3 of liquid soaked in, {:.2f} mm^3 of binder residue)\n", st.absorbed, n0,
             st.absorbed_volume * 1e9, st.residue_volume * 1e9);
  fmt::print("tallest standing layer: {:.2f} mm on paper (watercolor), {:.2f} mm on canvas (acrylic)\n", h_paper * 1e3, h_canvas * 1e3);
  fmt::print("top: pigment (blue watercolor, red acrylic); bottom: standing height, 0 .. {:.2f} mm\n", h_max * 1e3);
  fmt::print("wrote {}, and {} (lit, 1024 px, {:.0f} ms)\n", png.string(), lit_png.string(), lit_ms);
  return 0;
}
