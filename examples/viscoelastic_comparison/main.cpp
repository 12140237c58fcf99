// The paper's Figure 5: three paint blobs fall side by side onto a plate.
//   red    viscoelastic: the Jackson Pollock binder (mu_v = 80, mu_e = 1000; scenes::pollock_binder())
//   green  viscous only: the same viscosity, no elasticity
//   yellow basic: no elasticity and a thin viscosity (nu = 1e-4 m^2/s, 1/800 of the paint's; with nu = 0 the
//          splash leaves a one-particle film on the plate that never settles and drags the CFL step down)
// One simulation with elasticity::von_mises and viscosity::implicit (so the large viscosity does not force
// the viscous time-step limit on the whole scene). Writes side-view PNG frames (frame_NNNN.png: particles as
// dots) and, at the end, two lit views (render/lit.hpp), 1024 pixels wide: top_lit.png, the paint on the tray floor
// seen from above, and side_lit.png, the blobs from the front as a relief (see side_lit()).
//
//   viscoelastic_comparison [--out DIR] [--frames N] [--fps F] [--spacing S] [--threads N]
//     --out      output folder (default out/viscoelastic_comparison/)
//     --frames   number of frames (default 45)
//     --fps      frames per simulated second (default 30)
//     --spacing  particle spacing in m (default 0.004)
//     --threads  worker threads (default 0 = all cores)
//     --no-gradient-correction   raw Eq. A.4 velocity gradient (elasticity::von_mises setting)
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <numeric>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include <paintsph/output.hpp>
#include "scenes/viscoelastic_blobs.hpp"

#include "example_cli.hpp"

namespace ps = paintsph;
using ps::real;
using ps::vec3;

namespace {

struct options {
  std::filesystem::path out = "out/viscoelastic_comparison";
  int frames = 45;
  double fps = 30;
  double spacing = 0.004;
  bool correction = true;
  int threads = 0;
};

options parse(int argc, char** argv) {
  options o;
  example::parse_flags(argc, argv,
                       "viscoelastic_comparison [--out DIR] [--frames N] [--fps F] [--spacing S] [--threads N] [--no-gradient-correction]",
                       [&](std::string_view a, const auto& value) {
                         if (a == "--out")
                           o.out = value();
                         else if (a == "--frames")
                           o.frames = std::stoi(value());
                         else if (a == "--fps")
                           o.fps = std::stod(value());
                         else if (a == "--spacing")
                           o.spacing = std::stod(value());
                         else if (a == "--threads")
                           o.threads = std::stoi(value());
                         else if (a == "--no-gradient-correction")
                           o.correction = false;
                         else
                           return false;
                         return true;
                       });
  if (o.frames < 1 || !(o.fps > 0) || !(o.spacing > 1e-4 && o.spacing < 0.05) || o.threads < 0 || o.threads > 1024) {
    fmt::print(stderr, "bad option values\n");
    std::exit(2);
  }
  return o;
}

// Side view (x right, y up) of the scene box [x0, x1] x [y0, y1]; nearer particles (larger z) drawn last.
template <class Sim>
ps::image render(const Sim& sim, real x0, real x1, real y0, real y1, std::size_t width) {
  const real scale = static_cast<real>(width) / (x1 - x0);
  const std::size_t height = static_cast<std::size_t>((y1 - y0) * scale);
  ps::image img(width, height, ps::rgba8{245, 245, 240, 255});
  const int rad = std::max(2, static_cast<int>(real(0.6) * sim.settings().spacing * scale));
  auto splat = [&](const vec3& p, ps::rgba8 c) {
    const int cx = static_cast<int>((p.x() - x0) * scale), cy = static_cast<int>((y1 - p.y()) * scale);
    for (int dy = -rad; dy <= rad; ++dy)
      for (int dx = -rad; dx <= rad; ++dx) {
        if (dx * dx + dy * dy > rad * rad) continue;
        const int u = cx + dx, v = cy + dy;
        if (u >= 0 && v >= 0 && u < static_cast<int>(width) && v < static_cast<int>(height))
          img.at(static_cast<std::size_t>(u), static_cast<std::size_t>(v)) = c;
      }
  };
  for (const auto& p : sim.boundary().positions)  // the tray's floor and end walls; the front and back walls are left out
    if (std::abs(p.z()) < real(0.08)) splat(p, ps::rgba8{150, 150, 150, 255});
  const auto x = sim.particles().positions();
  const auto mat = sim.particles().materials();
  std::vector<std::size_t> order(x.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a].z() < x[b].z(); });
  real zmin = 1e9f, zmax = -1e9f;
  for (const auto& p : x) {
    zmin = std::min(zmin, p.z());
    zmax = std::max(zmax, p.z());
  }
  const ps::rgba8 base[3] = {{215, 40, 35, 255}, {40, 160, 60, 255}, {235, 200, 30, 255}};
  for (const std::size_t i : order) {
    const real shade = real(0.55) + real(0.45) * (zmax > zmin ? (x[i].z() - zmin) / (zmax - zmin) : real(1));
    const ps::rgba8 b = base[std::min<std::size_t>(mat[i], 2)];
    auto ch = [&](std::uint8_t c) { return static_cast<std::uint8_t>(static_cast<real>(c) * shade); };
    splat(x[i], ps::rgba8{ch(b.r), ch(b.g), ch(b.b), 255});
  }
  return img;
}

// Opaque display paints in the dots' colours (linear RGB of a unit layer over white and over black), one per blob
// (red viscoelastic, green viscous, yellow basic): a layer a quarter of a spacing `s` thick is one unit, so the blobs
// show their masstone and only their thin edges let the floor through.
ps::render::km_settings display_paints(real s) {
  ps::render::km_settings km;
  km.pigments = {ps::render::km_from_appearance("red", {real(0.68), real(0.03), real(0.02)}, {real(0.60), real(0.02), real(0.015)}),
                 ps::render::km_from_appearance("green", {real(0.03), real(0.36), real(0.05)}, {real(0.02), real(0.30), real(0.04)}),
                 ps::render::km_from_appearance("yellow", {real(0.82), real(0.58), real(0.02)}, {real(0.72), real(0.50), real(0.015)})};
  km.paper = {real(0.85), real(0.85), real(0.83)};
  km.thickness_scale = real(4) / s;
  return km;
}

// The paint as a particle source (V = m / rho0 of each particle's material) and a one-hot field of which blob each
// particle belongs to (3 components). `rest` and `share` hold the data the source points at.
template <class Sim>
ps::splat::particle_source paint_of(const Sim& sim, std::vector<real>& rest, std::vector<real>& share) {
  const ps::particle_set& f = sim.particles();
  rest.assign(f.size(), real(0));
  share.assign(f.size() * 3, real(0));
  for (std::size_t i = 0; i < f.size(); ++i) {
    rest[i] = sim.materials()[f.materials()[i]].rest_density;
    share[i * 3 + std::min<std::size_t>(f.materials()[i], 2)] = 1;
  }
  return {f.positions(), f.masses(), rest, 0, {}};
}

// The paint on the tray floor seen from above, lit, `width` pixels across the floor inside the walls (the walls are
// left out: 11 cm tall, they would shade the whole floor). Heights: the paint's thickness (volume per area, m / rho0
// of each particle's material, over the simulation's support), which is the surface of paint standing on a flat
// floor without overhangs. Colour: Kubelka-Munk of one opaque display paint per blob in the dots' colours (red
// viscoelastic, green viscous, yellow basic), its amount the blob's share of the top layer (top_field) times the
// thickness, over a light grey floor. Display colours, not the scene's:
// the blobs carry no pigment. Glossy where the paint stands a spacing thick. Sets `ms` to the render time.
template <class Sim>
ps::image top_lit(const Sim& sim, const ps::scenes::viscoelastic_blobs& scene, std::size_t width, double& ms) {
  const auto t0 = std::chrono::steady_clock::now();
  const real s = scene.spacing, half = scene.half_width(), depth = scene.tray_half_depth;
  const real pixel = 2 * half / static_cast<real>(width);
  ps::splat::plane_spec plane;  // u = +x, v = +z: row 0 is the back of the tray
  plane.origin = vec3(-half + real(0.5) * pixel, 0, -depth + real(0.5) * pixel);
  plane.spacing = pixel;
  plane.dims = {static_cast<int>(width), static_cast<int>(std::lround(2 * depth / pixel))};
  const auto w = static_cast<std::size_t>(plane.dims[0]), h = static_cast<std::size_t>(plane.dims[1]);

  std::vector<real> rest, share;
  const ps::splat::particle_source paint = paint_of(sim, rest, share);
  ps::splat::splat_settings st;
  st.support = sim.settings().support();
  const ps::splat::map2 thickness = ps::render::paint_thickness(paint, plane, st, real(0.5) * s);
  const ps::splat::map2 top = ps::render::top_field(paint, ps::splat::field_view::multi(share, 3), thickness, real(0.5) * s, st);
  std::vector<real> amount(w * h * 3);
  for (std::size_t p = 0; p < w * h; ++p)
    for (std::size_t q = 0; q < 3; ++q) amount[p * 3 + q] = top.values()[p * 3 + q] * thickness.values()[p];

  const ps::render::km_settings km = display_paints(s);
  ps::render::km_input in;
  in.width = w;
  in.height = h;
  in.layers.push_back(amount);
  const std::vector<real> colour = ps::render::kubelka_munk_reflectance(in, km);
  const std::vector<real> sheet(w * h, real(0));
  const std::vector<real> surface = ps::render::paint_surface(sheet, thickness.values());
  std::vector<real> gloss(w * h);
  for (std::size_t p = 0; p < gloss.size(); ++p) gloss[p] = std::clamp(thickness.values()[p] / s, real(0), real(1));
  ps::render::lit_settings ls;  // the gallery light: upper left, 40 degrees up
  ls.pixel_size = pixel;
  ls.shininess = 40;
  ls.specular = real(0.5);
  ps::image img = ps::render::lit_image({w, h, surface, colour, gloss}, ls);
  ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return img;
}

// The blobs seen from the front (along -z, x right, y up, as the dots), lit, `width` pixels across the tray inside its
// end walls, from the floor's bottom face to 1 cm above the paint. A relief, not a ray-traced side view: the height
// field toward the viewer is half the paint's thickness along z (m / rho0 over the simulation's support, as
// top_lit()), which is the front surface of a blob symmetric about the tray's middle plane z = 0 and without holes
// along z: the blobs start as spheres centred on it and fall straight down. Without cast shadows (they would fall on
// a backdrop standing in the middle plane, through the blobs). Colour: the blobs' shares averaged through the column
// (Shepard), as the display paints over a light backdrop; below the floor's top face its front face, grey. Sets `ms`.
template <class Sim>
ps::image side_lit(const Sim& sim, const ps::scenes::viscoelastic_blobs& scene, std::size_t width, double& ms) {
  const auto t0 = std::chrono::steady_clock::now();
  const real s = scene.spacing, half = scene.half_width(), floor = s;  // one spacing of the floor's front face
  real y_top = 0;
  for (const vec3& p : sim.particles().positions()) y_top = std::max(y_top, p.y());
  y_top += real(0.01);
  const real pixel = 2 * half / static_cast<real>(width);
  ps::splat::plane_spec plane;  // u = +x, v = -y: row 0 is the top; the normal u x v = -z points away from the viewer
  plane.origin = vec3(-half + real(0.5) * pixel, y_top - real(0.5) * pixel, 0);
  plane.v_axis = -vec3::UnitY();
  plane.spacing = pixel;
  plane.dims = {static_cast<int>(width), static_cast<int>(std::lround((y_top + floor) / pixel))};
  const auto w = static_cast<std::size_t>(plane.dims[0]), h = static_cast<std::size_t>(plane.dims[1]);

  std::vector<real> rest, share;
  const ps::splat::particle_source paint = paint_of(sim, rest, share);
  ps::splat::splat_settings st;
  st.support = sim.settings().support();
  const ps::splat::map2 thickness = ps::render::paint_thickness(paint, plane, st, real(0.5) * s);
  const ps::splat::map2 mean = ps::splat::splat_to_plane(paint, ps::splat::field_view::multi(share, 3), plane, st);
  std::vector<real> amount(w * h * 3), backdrop(w * h * 3), front(w * h);
  for (std::size_t p = 0; p < w * h; ++p) {
    const real y = y_top - (static_cast<real>(p / w) + real(0.5)) * pixel;
    // Below the floor's top face the floor stands in front of the paint (the kernel's tail reaches under it).
    const real t = y < 0 ? real(0) : thickness.values()[p];
    for (std::size_t q = 0; q < 3; ++q) {
      amount[p * 3 + q] = mean.values()[p * 3 + q] * t;
      backdrop[p * 3 + q] = y < 0 ? real(0.35) : real(0.88);
    }
    front[p] = real(0.5) * t;
  }
  ps::render::km_input in;
  in.width = w;
  in.height = h;
  in.layers.push_back(amount);
  in.paper_map = backdrop;
  const std::vector<real> colour = ps::render::kubelka_munk_reflectance(in, display_paints(s));
  std::vector<real> gloss(w * h);
  for (std::size_t p = 0; p < gloss.size(); ++p) gloss[p] = std::clamp(2 * front[p] / s, real(0), real(1));
  ps::render::lit_settings ls;  // the gallery light: upper left, 40 degrees up
  ls.pixel_size = pixel;
  ls.shininess = 40;
  ls.specular = real(0.5);
  ls.shadows = false;
  ps::image img = ps::render::lit_image({w, h, front, colour, gloss}, ls);
  ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return img;
}

}  // namespace

int main(int argc, char** argv) {
  const options opt = parse(argc, argv);
  example::options limits;
  limits.threads = opt.threads;
  const auto threads = example::limit_threads(limits);
  ps::scenes::viscoelastic_blobs scene;  // the paper's Figure 5; materials 0 red, 1 green, 2 yellow
  scene.spacing = static_cast<real>(opt.spacing);
  const real s = scene.spacing, half = scene.half_width(), top = scene.top();
  ps::simulation_builder<ps::scenes::viscoelastic_blobs_policies> b;
  scene.configure(b);
  ps::elasticity::von_mises::settings_type es;
  es.gradient_correction = opt.correction;
  auto sim = b.elasticity(es).build();
  const ps::fluid_material &red = sim.materials()[0], &green = sim.materials()[1], &yellow = sim.materials()[2];
  fmt::print("viscoelastic_comparison: {} fluid particles ({} per blob), {} plate particles, spacing {} m\n", sim.particles().size(),
             sim.particles().size() / 3, sim.boundary().size(), static_cast<double>(s));
  fmt::print("red: nu = {} m^2/s, mu_e = {} m^2/s^2, yield {}, decay {} /s; green: nu = {} m^2/s; yellow: nu = {} m^2/s\n",
             static_cast<double>(red.kinematic_viscosity), static_cast<double>(red.elasticity), static_cast<double>(red.yield_strain),
             static_cast<double>(red.elastic_decay), static_cast<double>(green.kinematic_viscosity),
             static_cast<double>(yellow.kinematic_viscosity));

  std::filesystem::create_directories(opt.out);
  const auto t0 = std::chrono::steady_clock::now();
  const real frame_dt = static_cast<real>(1.0 / opt.fps);
  std::size_t removed = 0;  // splashed over the tray and out of the domain (settings.remove_outside)
  const real x0 = -half - real(0.02), x1 = half + real(0.02), y0 = -real(0.02), y1 = top + real(0.015);
  for (int f = 0; f <= opt.frames; ++f) {
    if (f > 0) {
      const auto rep = sim.advance(frame_dt);
      if (rep.non_finite_state) {
        fmt::print(stderr, "frame {}: non-finite state, stopping\n", f);
        return 1;
      }
      removed += rep.removed_outside;
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      real vmax = 0;
      for (const auto& v : sim.particles().velocities()) vmax = std::max(vmax, v.norm());
      fmt::print(
          "frame {:3d}/{}  t = {:.3f} s  sub-steps {:3d}  dt {:.2e}..{:.2e} s  CG iterations {:4d}  pressure iterations {:4d}  max speed "
          "{:.2f} m/s  wall {:.1f} s\n",
          f, opt.frames, static_cast<double>(sim.time()), rep.substeps, static_cast<double>(rep.dt_min), static_cast<double>(rep.dt_max),
          rep.viscosity_iterations, rep.pressure_iterations, static_cast<double>(vmax), wall);
      std::fflush(stdout);
    }
    const auto path = opt.out / fmt::format("frame_{:04d}.png", f);
    ps::io::write_png(path, render(sim, x0, x1, y0, y1, 900));
  }
  double lit_ms = 0;
  ps::io::write_png(opt.out / "top_lit.png", top_lit(sim, scene, 1024, lit_ms));
  fmt::print("lit top view (top_lit.png, 1024 px): {:.0f} ms\n", lit_ms);
  ps::io::write_png(opt.out / "side_lit.png", side_lit(sim, scene, 1024, lit_ms));
  fmt::print("lit front view (side_lit.png, 1024 px): {:.0f} ms\n", lit_ms);
  // Height over width of each blob at the end: a blob that keeps its shape stays tall.
  const auto x = sim.particles().positions();
  const auto mat = sim.particles().materials();
  for (std::uint16_t k = 0; k < 3; ++k) {
    real lo = 1, hi = -1, left = 1, right = -1;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (mat[i] != k) continue;
      lo = std::min(lo, x[i].y());
      hi = std::max(hi, x[i].y());
      left = std::min(left, x[i].x());
      right = std::max(right, x[i].x());
    }
    fmt::print("{:>12}: height {:.1f} mm, width {:.1f} mm\n", sim.materials()[k].name, static_cast<double>(hi - lo) * 1e3,
               static_cast<double>(right - left) * 1e3);
  }
  fmt::print("{} particle(s) splashed over the tray and left the domain (removed)\n", removed);
  fmt::print("wrote {} frames to {}\n", opt.frames + 1, opt.out.string());
  return 0;
}
