// dam_break: the 3D Martin & Moyce dam break (scenes::dam_break, the validated scene) with PCISPH.
// Writes a side-view PNG (x-y, particles coloured by speed) and a binary PLY (velocity, density) per frame.
//
//   dam_break [--spacing m] [--duration s] [--fps n] [--out folder]
// Defaults: spacing 0.01 m (2000 particles), 1 s, 30 fps, out/dam_break.

#include <paintsph/core/image.hpp>
#include <paintsph/io/ply.hpp>
#include <paintsph/io/png.hpp>
#include <paintsph/output.hpp>
#include "scenes/scenes.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

namespace ps = paintsph;
using ps::real;
using ps::vec3;

namespace {

struct options {
  double spacing = 0.01, duration = 1.0, fps = 30;
  std::filesystem::path out = "out/dam_break";
};

[[noreturn]] void usage(const char* why) {
  fmt::print(stderr, "dam_break: {}\nusage: dam_break [--spacing m] [--duration s] [--fps n] [--out folder]\n", why);
  std::exit(2);
}

double parse_positive(const char* flag, const char* text) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v) || v <= 0)
    usage(fmt::format("{} needs a positive number, got '{}'", flag, text).c_str());
  return v;
}

options parse(int argc, char** argv) {
  options o;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--help" || a == "-h") usage("help");
    // Only a known flag takes the next argument, so an unknown last flag is reported as unknown.
    const auto value = [&]() -> const char* {
      if (i + 1 >= argc) usage(fmt::format("{} needs a value", a).c_str());
      return argv[++i];
    };
    if (a == "--spacing")
      o.spacing = parse_positive("--spacing", value());
    else if (a == "--duration")
      o.duration = parse_positive("--duration", value());
    else if (a == "--fps")
      o.fps = parse_positive("--fps", value());
    else if (a == "--out")
      o.out = value();
    else
      usage(fmt::format("unknown flag {}", a).c_str());
  }
  return o;
}

// Draws a filled disc of radius r pixels centred at (cx, cy).
void disc(ps::image& img, double cx, double cy, double r, ps::rgba8 c) {
  const auto w = static_cast<long>(img.width()), h = static_cast<long>(img.height());
  const long x0 = std::max(0L, static_cast<long>(std::floor(cx - r))), x1 = std::min(w - 1, static_cast<long>(std::ceil(cx + r)));
  const long y0 = std::max(0L, static_cast<long>(std::floor(cy - r))), y1 = std::min(h - 1, static_cast<long>(std::ceil(cy + r)));
  for (long y = y0; y <= y1; ++y)
    for (long x = x0; x <= x1; ++x) {
      const double dx = static_cast<double>(x) + 0.5 - cx, dy = static_cast<double>(y) + 0.5 - cy;
      if (dx * dx + dy * dy <= r * r) img.at(static_cast<std::size_t>(x), static_cast<std::size_t>(y)) = c;
    }
}

// Draws an axis-aligned rectangle outline (pixel coordinates, inclusive), t pixels thick.
void rect(ps::image& img, long x0, long y0, long x1, long y1, long t, ps::rgba8 c) {
  const auto w = static_cast<long>(img.width()), h = static_cast<long>(img.height());
  auto put = [&](long x, long y) {
    if (x >= 0 && y >= 0 && x < w && y < h) img.at(static_cast<std::size_t>(x), static_cast<std::size_t>(y)) = c;
  };
  for (long k = 0; k < t; ++k) {
    for (long x = x0 - k; x <= x1 + k; ++x) {
      put(x, y1 + k);  // floor
    }
    for (long y = y0; y <= y1 + k; ++y) {
      put(x0 - k, y);  // left wall
      put(x1 + k, y);  // right wall
    }
  }
}

// Side view (x right, y up) of the tank interior; speed colour scale 0..vmax m/s.
ps::image render(const ps::particle_set& p, const ps::aabb& tank, double spacing, double vmax) {
  const double px_per_m = 1000.0;  // 1 mm per pixel
  const long margin = 20;
  const double tw = static_cast<double>(tank.size().x()), th = static_cast<double>(tank.size().y());
  const auto w = static_cast<std::size_t>(std::lround(tw * px_per_m)) + 2 * margin;
  const auto h = static_cast<std::size_t>(std::lround(th * px_per_m)) + 2 * margin;
  ps::image img(w, h, ps::rgba8{255, 255, 255, 255});
  const auto to_x = [&](double x) { return static_cast<double>(margin) + (x - static_cast<double>(tank.lo.x())) * px_per_m; };
  const auto to_y = [&](double y) {
    return static_cast<double>(h) - static_cast<double>(margin) - (y - static_cast<double>(tank.lo.y())) * px_per_m;
  };
  rect(img, static_cast<long>(std::lround(to_x(static_cast<double>(tank.lo.x())))) - 1,
       static_cast<long>(std::lround(to_y(static_cast<double>(tank.hi.y())))),
       static_cast<long>(std::lround(to_x(static_cast<double>(tank.hi.x())))),
       static_cast<long>(std::lround(to_y(static_cast<double>(tank.lo.y())))), 3, ps::rgba8{60, 60, 60, 255});
  const double r = std::max(1.5, 0.5 * spacing * px_per_m);
  // Draw back to front (largest z first) so the nearest particles are on top.
  const auto x = p.positions();
  const auto v = p.velocities();
  std::vector<std::size_t> order(p.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return x[a].z() > x[b].z(); });
  for (const std::size_t i : order) {
    const double s = static_cast<double>(v[i].norm());
    disc(img, to_x(static_cast<double>(x[i].x())), to_y(static_cast<double>(x[i].y())), r, ps::colormap(s / vmax));
  }
  return img;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const options o = parse(argc, argv);
    ps::scenes::dam_break scene;
    scene.spacing = static_cast<real>(o.spacing);
    ps::simulation_builder<> b;
    scene.configure(b);
    auto sim = b.build();
    const auto tank = scene.tank();
    const auto frames = static_cast<std::size_t>(std::lround(o.duration * o.fps));
    const real frame_dt = static_cast<real>(1.0 / o.fps);
    // Colour scale: the free-fall speed of the column height, sqrt(2 g 2a).
    const double vmax = std::sqrt(2 * 9.81 * 2 * static_cast<double>(scene.a));
    std::filesystem::create_directories(o.out);
    fmt::print("dam break: {} fluid particles, {} wall particles, spacing {} m, {} frames at {} fps -> {}\n", sim.particles().size(),
               sim.boundary().size(), o.spacing, frames, o.fps, o.out.string());
    const auto write_frame = [&](std::size_t f) {
      ps::io::write_png(o.out / fmt::format("frame_{:04d}.png", f), render(sim.particles(), tank, o.spacing, vmax));
      ps::io::particle_fields fields;
      fields.velocity = true;
      fields.density = true;
      ps::io::write_particles_ply(o.out / fmt::format("frame_{:04d}.ply", f), sim.particles(), fields);
    };
    write_frame(0);
    const auto start = std::chrono::steady_clock::now();
    bool flagged = false;
    for (std::size_t f = 1; f <= frames; ++f) {
      const auto t0 = std::chrono::steady_clock::now();
      const auto r = sim.advance(frame_dt);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      write_frame(f);
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double eta = elapsed / static_cast<double>(f) * static_cast<double>(frames - f);
      const double n = static_cast<double>(std::max<std::size_t>(r.substeps, 1));
      fmt::print("frame {:4d}/{}  t = {:.4f} s  substeps {:4d}  pressure it/substep {:5.2f}  {:7.2f} ms/substep  ETA {:5.1f} s{}\n", f,
                 frames, static_cast<double>(sim.time()), r.substeps, static_cast<double>(r.pressure_iterations) / n, ms / n, eta,
                 r.any_flag() ? "  [flags set]" : "");
      flagged = flagged || r.non_finite_state;
    }
    fmt::print("frames written to {}\n", std::filesystem::absolute(o.out).lexically_normal().string());
    return flagged ? 1 : 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "dam_break: {}\n", e.what());
    return 1;
  }
}
