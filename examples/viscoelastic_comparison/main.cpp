// The paper's Figure 5: three paint blobs fall side by side onto a plate.
//   red    viscoelastic: the Jackson Pollock binder (mu_v = 80, mu_e = 1000; scenes::pollock_binder())
//   green  viscous only: the same viscosity, no elasticity
//   yellow basic: no elasticity and a thin viscosity (nu = 1e-4 m^2/s, 1/800 of the paint's; with nu = 0 the
//          splash leaves a one-particle film on the plate that never settles and drags the CFL step down)
// One simulation with elasticity::von_mises and viscosity::implicit (so the large viscosity does not force
// the viscous time-step limit on the whole scene). Writes side-view PNG frames.
//
//   viscoelastic_comparison [--out DIR] [--frames N] [--fps F] [--spacing S]
//     --out      output folder (default out/viscoelastic_comparison/)
//     --frames   number of frames (default 45)
//     --fps      frames per simulated second (default 30)
//     --spacing  particle spacing in m (default 0.004)
//     --no-gradient-correction   raw Eq. A.4 velocity gradient (elasticity::von_mises setting)
#include <algorithm>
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
};

options parse(int argc, char** argv) {
  options o;
  example::parse_flags(argc, argv, "viscoelastic_comparison [--out DIR] [--frames N] [--fps F] [--spacing S] [--no-gradient-correction]",
                       [&](std::string_view a, const auto& value) {
                         if (a == "--out")
                           o.out = value();
                         else if (a == "--frames")
                           o.frames = std::stoi(value());
                         else if (a == "--fps")
                           o.fps = std::stod(value());
                         else if (a == "--spacing")
                           o.spacing = std::stod(value());
                         else if (a == "--no-gradient-correction")
                           o.correction = false;
                         else
                           return false;
                         return true;
                       });
  if (o.frames < 1 || !(o.fps > 0) || !(o.spacing > 1e-4 && o.spacing < 0.05)) {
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

}  // namespace

int main(int argc, char** argv) {
  const options opt = parse(argc, argv);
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
