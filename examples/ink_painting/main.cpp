// ink_painting: the seed program (Clavet 2005 ink on a canvas) with paintsph.
//
// A brush-stroke image (stroke.png, made by make_stroke.py) is thresholded into two layers of ink
// particles on a tilted canvas. Clavet double density relaxation and viscosity impulses move them;
// every frame the particles near the canvas stamp textured dabs, so where ink lingers the mark
// darkens. Halfway through, a scripted drag (the seed's left-click-and-drag) pulls the dot across
// the canvas. Canvas frames and the final painting go to --out (default out/ink_painting/).
//
//   ink_painting [--out DIR] [--image PNG] [--seconds T] [--frames-every N]

#include <paintsph/output.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "example_cli.hpp"

namespace ps = paintsph;
using ps::real;
using ps::vec3;

namespace {
using ink_policies = ps::policies<ps::neighbor::uniform_grid, ps::pressure::clavet_relaxation, ps::viscosity::clavet_impulses>;

struct options {
  std::filesystem::path out = "out/ink_painting";
  std::filesystem::path image = std::filesystem::path(PAINTSPH_INK_EXAMPLE_DIR) / "stroke.png";
  real seconds = 2;
  int frames_every = 10;
};

options parse(int argc, char** argv) {
  options o;
  example::parse_flags(argc, argv, "ink_painting [--out DIR] [--image PNG] [--seconds T] [--frames-every N]",
                       [&](std::string_view a, const auto& value) {
                         if (a == "--out")
                           o.out = value();
                         else if (a == "--image")
                           o.image = value();
                         else if (a == "--seconds")
                           o.seconds = static_cast<real>(std::stod(value()));
                         else if (a == "--frames-every")
                           o.frames_every = std::max(1, std::stoi(value()));
                         else
                           return false;
                         return true;
                       });
  return o;
}
}  // namespace

int main(int argc, char** argv) try {
  const options opt = parse(argc, argv);
  const real s = real(1e-3);       // particle spacing = image pixel size, m
  const real margin = real(0.02);  // canvas beyond the image, m (more below it, where the ink runs)

  // Ink particles from the image: 2 layers on the x-z plane, y up.
  ps::shapes::image_mask_settings mask;
  mask.threshold = real(0.5);
  mask.layers = 2;
  mask.pixel_size = s;
  const ps::shape ink_shape = ps::shapes::image_mask(opt.image, mask);
  const vec3 extent = ink_shape.bounds.hi - ink_shape.bounds.lo;
  const real width = ink_shape.bounds.hi.x() + s / 2, depth = ink_shape.bounds.hi.z() + s / 2;

  // The canvas: a wall plate three spacings thick whose top face is y = 0.
  const vec3 plate_lo(-margin, -3 * s, -margin), plate_hi(width + margin, 0, depth + 2 * margin);
  ps::simulation_settings st;
  st.spacing = s;
  // A tilted canvas: gravity has a part along the canvas, down the image (+z). It is scaled down from
  // 9.81 m/s^2 (2 m/s^2 into the canvas, 0.8 m/s^2 along it) so the ink creeps over a few centimetres in
  // the two seconds shown, as in the seed program, instead of running off the sheet.
  st.gravity = vec3(0, real(-2), real(0.8));
  st.domain = ps::aabb{plate_lo - vec3::Constant(4 * s), plate_hi + vec3(4 * s, real(0.03), 4 * s)};
  st.max_dt = real(1) / 240;

  ps::fluid_material ink;
  ink.name = "ink";
  auto sim = ps::simulation_builder<ink_policies>{}
                 .settings(st)
                 .add_wall(ps::shapes::box(plate_lo, plate_hi))
                 .add_fluid(ink, ink_shape)
                 .pressure({.stiffness = 10, .near_stiffness = 5})
                 .viscosity({.sigma = 50, .beta = real(0.5), .wall_drag = 60})
                 .build();
  fmt::print("ink_painting: {} ink particles from {} ({} m x {} m, 2 layers), {} canvas particles, h = {} m\n", sim.particles().size(),
             opt.image.string(), extent.x() + s, extent.z() + s, sim.boundary().size(), sim.kernel().support());

  // The paper the ink stamps onto: twice the particle resolution, covering the plate.
  ps::ink::canvas_settings cs;
  cs.pixel_size = s / 2;
  cs.origin = vec3(plate_lo.x(), 0, plate_lo.z());
  cs.width = static_cast<std::size_t>(std::lround((plate_hi.x() - plate_lo.x()) / cs.pixel_size));
  cs.height = static_cast<std::size_t>(std::lround((plate_hi.z() - plate_lo.z()) / cs.pixel_size));
  cs.stamp_distance = real(2.5) * s;
  cs.dab_radius = real(1.5) * s;
  cs.ink_per_dab = real(0.008);
  cs.texture_strength = real(0.6);
  cs.texture_scale = real(3) * s;
  ps::ink::canvas paper(cs);

  // The scripted drag: grab the dot at 0.8 s and pull it down-left for 0.5 s.
  const vec3 dot(real(0.140), s, real(0.018));
  const vec3 drag_to(real(0.105), s, real(0.075));
  const real drag_start = real(0.8), drag_end = real(1.3);
  ps::drag_handle handle;

  const real frame_dt = real(1) / 60;
  const int frames = static_cast<int>(std::lround(opt.seconds / frame_dt));
  std::filesystem::create_directories(opt.out);
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t substeps = 0, dropped = 0;
  for (int f = 0; f < frames; ++f) {
    const real t = static_cast<real>(sim.time());
    if (t >= drag_start && t < drag_end) {
      if (handle.empty()) {
        handle = ps::grab(sim.particles(), dot, real(0.009));
        fmt::print("  t = {:.2f} s: grabbed {} particles at the dot\n", t, handle.size());
        std::fflush(stdout);
      }
      const real u = std::min(real(1), (t + frame_dt - drag_start) / (drag_end - drag_start));
      ps::drag(sim.particles(), handle, dot + u * (drag_to - dot), real(30), frame_dt);
    } else if (!handle.empty() && t >= drag_end) {
      handle = {};
      fmt::print("  t = {:.2f} s: released\n", t);
    }
    const ps::step_report r = sim.advance(frame_dt);
    substeps += r.substeps;
    // Ink that ran off the canvas edge and fell below it is gone.
    {
      auto& p = sim.particles();
      std::vector<std::uint8_t> fallen(p.size(), 0);
      std::size_t any = 0;
      for (std::size_t i = 0; i < p.size(); ++i) any += (fallen[i] = p.positions()[i].y() < -3 * s ? 1 : 0);
      if (any > 0) dropped += p.remove_if(fallen);
    }
    if (r.non_finite_state) fmt::print("  warning: non-finite state at t = {:.3f} s (rolled back)\n", t);
    paper.stamp(sim.particles().positions());
    if ((f + 1) % opt.frames_every == 0 || f + 1 == frames) {
      const auto path = opt.out / fmt::format("frame_{:04d}.png", f + 1);
      ps::ink::write_png(path, paper);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      fmt::print("  frame {:4d}  t = {:.3f} s  sub-steps {:3d} (dt {:.2e} s)  ink {:10.1f}  {}  [{:.0f} ms]\n", f + 1, sim.time(),
                 r.substeps, r.dt, paper.total_ink(), r.any_flag() ? "flags" : "ok", ms);
      std::fflush(stdout);
    }
  }
  const auto final_path = opt.out / "painting.png";
  ps::ink::write_png(final_path, paper);
  const double s_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  fmt::print("done: {:.2f} s simulated in {} sub-steps, {:.2f} s wall; {} particles ran off the canvas; painting: {}\n",
             static_cast<double>(sim.time()), substeps, s_wall, dropped, final_path.string());
  return 0;
} catch (const std::exception& e) {
  fmt::print(stderr, "ink_painting: {}\n", e.what());
  return 1;
}
