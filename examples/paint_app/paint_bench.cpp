// paint_bench: frames per second of the paint app's session without a window. A block of paint of about
// --particles particles rests on the canvas and the brush paints a circle over it while --frames frames of 1/60 s
// are simulated in full (no frame budget) and rendered to RGBA (Kubelka-Munk), as the app does every frame.
//
//   paint_bench [--paint ink|watercolor|acrylic] [--particles N] [--frames N] [--threads N]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <numbers>
#include <string>
#include <string_view>
#include <thread>

#include <fmt/format.h>
#include <oneapi/tbb/global_control.h>

#include "paint_session.hpp"

namespace {
[[noreturn]] void usage(const std::string& error) {
  fmt::print(stderr, "{}usage: paint_bench [--paint ink|watercolor|acrylic] [--particles N] [--frames N] [--threads N]\n",
             error.empty() ? "" : fmt::format("paint_bench: {}\n", error));
  std::exit(error.empty() ? 0 : 2);
}

long whole(std::string_view flag, const std::string& v, long lo, long hi) {
  std::size_t used = 0;
  long x = 0;
  try {
    x = std::stol(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || x < lo || x > hi) usage(fmt::format("{} needs a whole number in [{}, {}], got '{}'", flag, lo, hi, v));
  return x;
}
}  // namespace

int main(int argc, char** argv) try {
  paint_app::paint_kind paint = paint_app::paint_kind::ink;
  long particles = 20'000, frames = 120, threads = 0;
  for (int a = 1; a < argc; ++a) {
    const std::string_view f = argv[a];
    if (f == "--help" || f == "-h") usage("");
    if (a + 1 >= argc) usage(fmt::format("{} needs a value (or is unknown)", f));
    const std::string v = argv[++a];
    if (f == "--paint") {
      const auto k = paint_app::parse_paint(v);
      if (!k) usage(fmt::format("unknown paint '{}' (ink, watercolor or acrylic)", v));
      paint = *k;
    } else if (f == "--particles") {
      particles = whole(f, v, 100, 50'000);
    } else if (f == "--frames") {
      frames = whole(f, v, 1, 100'000);
    } else if (f == "--threads") {
      threads = whole(f, v, 1, 1024);
    } else {
      usage(fmt::format("unknown option '{}'", f));
    }
  }
  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));

  paint_app::paint_session session;
  session.set_paint(paint);
  // Two layers over a centred square of the canvas holding `particles`.
  const auto& st = session.settings();
  const double columns = (st.canvas_width / st.spacing) * (st.canvas_height / st.spacing);
  const double side = std::min(0.96, std::sqrt(static_cast<double>(particles) / (2 * columns)));
  session.add_paint_block(0.5 - side / 2, 0.5 - side / 2, 0.5 + side / 2, 0.5 + side / 2, 2);
  const std::size_t n0 = session.particle_count();
  for (int f = 0; f < 5; ++f) {  // settle the block's first contact with the canvas
    (void)session.step(1.0 / 60);
    (void)session.render();
  }
  session.press_paint(0.5 + 0.3 * side, 0.5);
  session.set_pigment(1);
  double sim = 0, render = 0;
  std::size_t substeps = 0, n_sum = 0, flagged = 0, corrections = 0;
  double worst_mean = 0, worst_max = 0;  // compression (rho - rho0) / rho0: largest sub-step mean, largest particle's
  // The frames that start with at least half the particles laid (watercolor soaks in: its count falls), timed alone.
  std::size_t heavy = 0;
  double heavy_seconds = 0;
  paintsph::stage_times times;
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  for (long f = 0; f < frames; ++f) {
    const double phi = 2 * std::numbers::pi * static_cast<double>(f) / 120.0;
    session.move(0.5 + 0.3 * side * std::cos(phi), 0.5 + 0.3 * side * std::sin(phi));
    const bool full = 2 * session.particle_count() >= n0;
    const auto f0 = std::chrono::steady_clock::now();
    const paint_app::frame_report r = session.step(1.0 / 60);
    sim += r.seconds;
    substeps += r.step.substeps;
    corrections += r.step.pressure_iterations;
    flagged += r.step.pressure_not_converged || r.step.non_finite_state || r.step.dt_at_minimum ? 1 : 0;
    worst_mean = std::max(worst_mean, static_cast<double>(r.step.mean_density_error));
    worst_max = std::max(worst_max, static_cast<double>(r.step.max_density_error));
    times.neighbors += r.step.times.neighbors;
    times.density += r.step.times.density;
    times.pressure += r.step.times.pressure;
    times.viscosity += r.step.times.viscosity + r.step.times.elasticity;
    times.diffusion += r.step.times.diffusion;
    times.absorption += r.step.times.absorption + r.step.times.removal;
    times.integrate += r.step.times.integrate;
    const auto r0 = std::chrono::steady_clock::now();
    (void)session.render();
    const auto f1 = std::chrono::steady_clock::now();
    render += std::chrono::duration<double>(f1 - r0).count();
    if (full) {
      ++heavy;
      heavy_seconds += std::chrono::duration<double>(f1 - f0).count();
    }
    n_sum += session.particle_count();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Processor time of this process (all its threads): on a machine shared with other work the wall time shows the
  // share we got, the processor time what the frames cost.
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  const auto fr = static_cast<double>(frames);
  fmt::print(
      "paint_bench: {} with {} threads: {:.1f} frames/s of 1/60 s ({:.1f} ms per frame: simulation {:.1f} ms, render {:.1f} ms), "
      "{:.1f} sub-steps per frame ({:.2f} pressure corrections each), {} particles laid, {:.0f} on average over {} frames, {} at the end\n",
      paint_app::name(paint), threads > 0 ? std::to_string(threads) : std::string("all"), fr / wall, 1e3 * wall / fr, 1e3 * sim / fr,
      1e3 * render / fr, static_cast<double>(substeps) / fr,
      static_cast<double>(corrections) / static_cast<double>(std::max<std::size_t>(substeps, 1)), n0, static_cast<double>(n_sum) / fr,
      frames, session.particle_count());
  fmt::print(
      "  per frame, ms: neighbours {:.1f}, density {:.1f}, pressure {:.1f}, viscosity + elasticity {:.1f}, diffusion {:.1f}, "
      "absorption + removal {:.1f}, integration {:.1f}\n",
      1e3 * times.neighbors / fr, 1e3 * times.density / fr, 1e3 * times.pressure / fr, 1e3 * times.viscosity / fr,
      1e3 * times.diffusion / fr, 1e3 * times.absorption / fr, 1e3 * times.integrate / fr);
  const double workers =
      static_cast<double>(threads > 0 ? static_cast<unsigned>(threads) : std::max(1u, std::thread::hardware_concurrency()));
  fmt::print(
      "  processor time {:.1f} ms per frame: {:.1f} frames/s if each of the {} threads had a core to itself; {} frames flagged (pressure "
      "not converged, non-finite or dt at minimum)\n",
      1e3 * cpu / fr, fr / cpu * workers, workers, flagged);
  // PCISPH's compression (ink's Clavet relaxation has no such bound: its density is not held to rho0).
  if (paint != paint_app::paint_kind::ink)
    fmt::print("  compression (rho - rho0) / rho0 at most {:.2f}% as a sub-step's mean, {:.2f}% at a particle\n", 100 * worst_mean,
               100 * worst_max);
  if (heavy > 0)
    fmt::print("  the {} frames that started with at least half the particles laid ({}): {:.1f} frames/s\n", heavy, (n0 + 1) / 2,
               static_cast<double>(heavy) / heavy_seconds);
  return 0;
} catch (const std::exception& e) {
  fmt::print(stderr, "paint_bench: {}\n", e.what());
  return 1;
}
