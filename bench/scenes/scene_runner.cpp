// scene_runner: whole scenes for a fixed number of steps at each thread count; prints steps per second and
// a hash of the full state after the run as CSV, and can check that hash against committed values (after
// the idea of Jolt Physics' PerformanceTest). The same hash for every thread count, build type and run is
// the library's determinism promise; a test (bench/CMakeLists.txt) runs every scene with --validate-hash.
//
//   scene_runner --scene NAME|all [--threads 1,2] [--steps N] [--validate-hash] [--write-hash]
//                [--hash-file PATH] [--verbose] [--list]
//     --scene          a scene from --list, or all
//     --threads        thread counts to run, each on a fresh scene (default 1 .. hardware threads)
//     --steps          steps per run (default: the scene's own, the one the committed hashes are for)
//     --validate-hash  compare each run's hash with the committed one (scene_hashes.txt); exit 1 on a
//                      mismatch, a missing entry, or thread counts that disagree
//     --write-hash     add or replace this scene/precision/steps line in the hash file (only when every
//                      thread count gave the same hash)
//     --hash-file      the hash file (default: bench/scenes/scene_hashes.txt of the source tree)
//     --list           the scenes and their default steps
//     --verbose        one line per step on stderr (sub-steps, dt range, particles, flags)
//
// One step is one sim.advance(frame_dt) with frame_dt = 1/60 s, a display frame; each scene takes its own
// adaptive sub-steps inside (CSV column substeps), so steps_per_second is frames per second of wall time.
// The clock covers the steps only (with the work a scene does between them, e.g. the ink canvas stamp),
// not the scene setup or the hash.
//
// CSV columns: scene,precision,threads,steps,particles,wall_s,steps_per_second,substeps,hash
// (particles: fluid particles at the end of the run; precision: float or double, the library build's;
// hash: ps::state_hash of the final state, see include/paintsph/core/state_hash.hpp).

#include <paintsph/core/state_hash.hpp>
#include <paintsph/paintsph.hpp>
#include <paintsph/scenes/flower.hpp>
#include <paintsph/scenes/logo.hpp>
#include <paintsph/scenes/pollock.hpp>
#include <paintsph/scenes/scenes.hpp>
#include <paintsph/scenes/viscoelastic_blobs.hpp>

#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "../common/thread_counts.hpp"

namespace ps = paintsph;
using ps::real;
using ps::vec3;

namespace {

constexpr real frame_dt = real(1) / 60;  // one step, s
constexpr std::string_view precision_name = ps::is_double_precision ? "double" : "float";

#ifdef PAINTSPH_SCENE_HASHES
constexpr const char* default_hash_file = PAINTSPH_SCENE_HASHES;
#else
constexpr const char* default_hash_file = "bench/scenes/scene_hashes.txt";
#endif
#ifndef PAINTSPH_SOURCE_ROOT
#define PAINTSPH_SOURCE_ROOT "."
#endif

// The source tree, whose examples/ hold the flower and logo masks: $PAINTSPH_SOURCE_DIR if set (as for the
// tests), else the tree this program was configured from.
std::filesystem::path source_root() {
  const char* env = std::getenv("PAINTSPH_SOURCE_DIR");
  return env != nullptr && *env != 0 ? std::filesystem::path(env) : std::filesystem::path(PAINTSPH_SOURCE_ROOT);
}

// What one run measured.
struct run_result {
  std::size_t particles = 0;   // fluid particles at the end
  std::size_t substeps = 0;    // total over the steps
  double wall_s = 0;           // the steps only
  std::uint64_t hash = 0;      // final state
  std::size_t non_finite = 0;  // steps that reported non_finite_state (rolled back)
};

using clock_type = std::chrono::steady_clock;

bool verbose = false;  // --verbose: one line per step on stderr

double seconds_since(clock_type::time_point t0) { return std::chrono::duration<double>(clock_type::now() - t0).count(); }

// Advances `steps` frames, calling before(sim, step) ahead of each advance and after(sim) behind it (both
// timed: they are part of what the scene does per frame).
template <class Sim, class Before, class After>
void drive(Sim& sim, std::size_t steps, run_result& r, Before&& before, After&& after) {
  const auto t0 = clock_type::now();
  for (std::size_t s = 0; s < steps; ++s) {
    before(sim, s);
    const ps::step_report rep = sim.advance(frame_dt);
    r.substeps += rep.substeps;
    if (rep.non_finite_state) ++r.non_finite;
    after(sim);
    if (verbose)
      fmt::print(stderr, "  step {:4}  t = {:.4f} s  {:4} sub-steps  dt {:.2e} .. {:.2e} s  {:6} particles{}{}{}{}\n", s + 1,
                 static_cast<double>(sim.time()), rep.substeps, static_cast<double>(rep.dt_min), static_cast<double>(rep.dt_max),
                 sim.particles().size(), rep.pressure_not_converged ? "  pressure_not_converged" : "",
                 rep.particles_left_domain ? "  particles_left_domain" : "", rep.dt_at_minimum ? "  dt_at_minimum" : "",
                 rep.non_finite_state ? "  non_finite_state" : "");
  }
  r.wall_s = seconds_since(t0);
  r.particles = sim.particles().size();
}

// Builds `scene` (scene.configure) with policies P and runs it for `steps` steps, calling before(sim, step)
// ahead of each one (a scene's per-frame work, timed with it: emitting paint, releasing letters).
template <class P, class Scene, class Before>
run_result run_scene(Scene& scene, std::size_t steps, Before&& before) {
  ps::simulation_builder<P> b;
  scene.configure(b);
  auto sim = b.build();
  run_result r;
  drive(sim, steps, r, before, [](auto&) {});
  r.hash = ps::state_hash(sim);
  return r;
}
template <class P, class Scene>
run_result run_scene(Scene& scene, std::size_t steps) {
  return run_scene<P>(scene, steps, [](auto&, std::size_t) {});
}

// A validated scene of scenes.hpp at its default 1 cm spacing with the default policies (PCISPH, explicit
// viscosity): hydrostatic = scenes::hydrostatic_column (2,000 water particles settling from the lattice),
// dam_break = scenes::dam_break (2,000 particles, a = 0.1 m).
template <class Scene>
run_result run_default_scene(std::size_t steps) {
  Scene scene;
  return run_scene<ps::policies<>>(scene, steps);
}

// ink: the Clavet ink system of examples/ink_painting and bench/scenes/ink_bench.cpp. A 40 x 40 sheet of ink,
// two layers at 1 mm (3,200 particles), on a wall plate under the tilted-canvas gravity; double density
// relaxation and viscosity impulses. Every step stamps the particles onto an ink::canvas (hashed too),
// removes ink that ran off the plate, and from step 10 to 25 a scripted drag pulls a patch across.
run_result run_ink(std::size_t steps) {
  using pol = ps::policies<ps::neighbor::uniform_grid, ps::pressure::clavet_relaxation, ps::viscosity::clavet_impulses>;
  const real s = real(1e-3);
  const std::size_t side = 40;
  std::vector<vec3> pts;
  for (std::size_t l = 0; l < 2; ++l)
    for (std::size_t z = 0; z < side; ++z)
      for (std::size_t x = 0; x < side; ++x)
        pts.emplace_back((static_cast<real>(x) + real(0.5)) * s, (static_cast<real>(l) + real(0.5)) * s,
                         (static_cast<real>(z) + real(0.5)) * s);
  const real w = static_cast<real>(side) * s, margin = 5 * s;
  const vec3 lo(-margin, -3 * s, -margin), hi(w + margin, 0, w + margin);
  ps::simulation_settings st;
  st.spacing = s;
  st.gravity = vec3(0, -2, real(0.8));
  st.domain = ps::aabb{lo - vec3::Constant(4 * s), hi + vec3(4 * s, 20 * s, 4 * s)};
  st.max_dt = real(1) / 240;
  auto sim = ps::simulation_builder<pol>{}
                 .settings(st)
                 .add_wall(ps::shapes::box(lo, hi))
                 .add_fluid(ps::fluid_material{}, ps::shapes::points(std::move(pts), "ink sheet"))
                 .pressure({.stiffness = 10, .near_stiffness = 5})
                 .viscosity({.sigma = 50, .beta = real(0.5), .wall_drag = 60})
                 .build();
  ps::ink::canvas_settings cs;
  cs.pixel_size = s / 2;
  cs.origin = vec3(lo.x(), 0, lo.z());
  cs.width = static_cast<std::size_t>(std::lround((hi.x() - lo.x()) / cs.pixel_size));
  cs.height = static_cast<std::size_t>(std::lround((hi.z() - lo.z()) / cs.pixel_size));
  cs.stamp_distance = real(2.5) * s;
  cs.dab_radius = real(1.5) * s;
  cs.ink_per_dab = real(0.008);
  cs.texture_scale = 3 * s;
  ps::ink::canvas paper(cs);
  const vec3 grab_at(real(0.02), s, real(0.02)), drag_to(real(0.012), s, real(0.03));
  ps::drag_handle handle;
  run_result r;
  drive(
      sim, steps, r,
      [&](auto& sm, std::size_t step) {
        if (step == 10) handle = ps::grab(sm.particles(), grab_at, real(0.004));
        if (step >= 10 && step < 25) {
          const real u = static_cast<real>(step - 9) / 15;
          (void)ps::drag(sm.particles(), handle, grab_at + u * (drag_to - grab_at), real(30), frame_dt);
        }
      },
      [&](auto& sm) {
        auto& p = sm.particles();
        std::vector<std::uint8_t> fallen(p.size(), 0);
        bool any = false;
        for (std::size_t i = 0; i < p.size(); ++i)
          if (p.positions()[i].y() < -3 * s) {
            fallen[i] = 1;
            any = true;
          }
        if (any) p.remove_if(fallen);
        (void)paper.stamp(p.positions());
      });
  ps::fnv1a_64 h;
  ps::hash_simulation(h, sim);
  h.text("ink canvas");
  ps::hash_append(h, std::span<const float>(paper.ink()));
  r.hash = h.value();
  return r;
}

// viscoelastic: scenes::viscoelastic_blobs, the paper's Figure 5 (examples/viscoelastic_comparison) at 6 mm: a
// Pollock-binder blob (mu_v = 80, mu_e = 1000, von Mises), a viscous-only blob and a thin one fall into a tray;
// PCISPH, implicit viscosity, elasticity::von_mises (about 800 particles).
run_result run_viscoelastic(std::size_t steps) {
  ps::scenes::viscoelastic_blobs scene;
  scene.spacing = real(0.006);
  return run_scene<ps::scenes::viscoelastic_blobs_policies>(scene, steps);
}

// drop_on_paper: diffusion and absorption (after examples/drop_on_paper). A blue and a yellow watercolour
// drop (r = 4 mm at 1 mm, about 530 particles) fall side by side onto absorbent paper with a grain texture,
// run together, mix by Fick diffusion (D raised to 1e-6 m^2/s so the mixing shows within the run) and
// soak in (Lucas-Washburn, pigment left on the paper map).
run_result run_drop_on_paper(std::size_t steps) {
  using pol = ps::policies<ps::neighbor::uniform_grid, ps::pressure::pcisph, ps::viscosity::explicit_laplacian, ps::elasticity::none,
                           ps::diffusion::fick, ps::absorption::lucas_washburn>;
  const real s = real(1e-3), r0 = real(0.004), half = real(0.02);
  ps::fluid_material blue;
  blue.name = "blue watercolour";
  blue.kinematic_viscosity = real(1e-4);
  blue.diffusivity = real(1e-6);
  blue.absorbable_fraction = real(0.95);
  blue.concentrations = {real(0.2), real(0)};
  ps::fluid_material yellow = blue;
  yellow.name = "yellow watercolour";
  yellow.concentrations = {real(0), real(0.2)};
  ps::paper_material paper;
  paper.capillary_radius = real(2e-7);
  paper.porosity = real(0.5);
  paper.thickness = real(0.003);  // its pores hold 1.5 mm of liquid: the middle of the stain saturates
  paper.absorbency_columns = 8;
  paper.absorbency_cell = real(1.5e-3);
  for (std::uint32_t k = 0; k < 64; ++k) {  // a fixed grain in [0.4, 1.6] (integer hash, the same everywhere)
    std::uint32_t x = k * 2654435761U;
    x ^= x >> 15;
    paper.absorbency.push_back(real(0.4) + real(1.2) * static_cast<real>(x % 1024U) / real(1023));
  }
  ps::simulation_settings st;
  st.spacing = s;
  st.max_dt = real(1e-3);
  st.domain = ps::aabb{vec3(-2 * half, -real(0.01), -2 * half), vec3(2 * half, real(0.03), 2 * half)};
  auto sim = ps::simulation_builder<pol>{}
                 .settings(st)
                 .add_paper(paper, ps::shapes::box(vec3(-half, -3 * s, -half), vec3(half, 0, half)))
                 .add_fluid(blue, ps::shapes::sphere(vec3(-r0, r0 + real(0.002), 0), r0), vec3(0, real(-0.1), 0))
                 .add_fluid(yellow, ps::shapes::sphere(vec3(r0 + s, r0 + real(0.002), 0), r0), vec3(0, real(-0.1), 0))
                 .build();
  run_result r;
  drive(
      sim, steps, r, [](auto&, std::size_t) {},
      [&](auto& sm) {  // liquid that ran off the sheet and fell below it is gone (as in the ink scene)
        auto& p = sm.particles();
        std::vector<std::uint8_t> fallen(p.size(), 0);
        bool any = false;
        for (std::size_t i = 0; i < p.size(); ++i)
          if (p.positions()[i].y() < -3 * s) {
            fallen[i] = 1;
            any = true;
          }
        if (any) p.remove_if(fallen);
      });
  r.hash = ps::state_hash(sim);
  return r;
}

// pollock: scenes::pollock (Figure 6) on the canvas of tests/scenes/pollock_test.cpp at 2.5 mm: three moving nozzles pour
// and drip acrylic onto a canvas (implicit viscosity, von Mises, curvature Fick); scene.emit() adds the
// paint before every step.
run_result run_pollock(std::size_t steps) {
  ps::scenes::pollock scene;  // the scene's own 2.5 mm spacing
  scene.canvas_width = real(0.1);
  scene.canvas_depth = real(0.08);
  scene.nozzle_height = real(0.04);
  scene.sweep = real(0.6);
  scene.path_frequency = real(8);
  return run_scene<ps::scenes::pollock_policies>(scene, steps, [&](auto& sm, std::size_t) { (void)scene.emit(sm, frame_dt); });
}

// flower: scenes::flower (Figure 7) at the size of tests/scenes/flower_test.cpp: the shipped mask seeded as
// a wash and watercolour binder on absorbent paper, 0.5 mm (curvature Fick, Lucas-Washburn).
run_result run_flower(std::size_t steps) {
  ps::scenes::flower scene;
  scene.mask = source_root() / "examples/flower/flower_mask.png";
  scene.spacing = real(5e-4);
  scene.size = real(0.02);
  scene.margin = real(0.002);
  return run_scene<ps::scenes::flower::policies_type>(scene, steps);
}

// logo: scenes::logo_into_solvent (Figure 8) at the size of tests/scenes/logo_test.cpp: the PSPH letters
// fall one after another (every 0.05 s) into solvent over absorbent paper, 1.6 mm; scene.release() adds
// the letters before each step.
run_result run_logo(std::size_t steps) {
  ps::scenes::logo_into_solvent scene;
  scene.mask = source_root() / "examples/logo_into_solvent/logo.png";
  scene.spacing = real(1.6e-3);
  scene.release_interval = real(0.05);
  return run_scene<ps::scenes::logo_policies>(scene, steps, [&](auto& sm, std::size_t) { (void)scene.release(sm); });
}

struct scene_entry {
  std::string_view name;
  std::size_t steps;  // default (the committed hashes are for it)
  std::string_view about;
  run_result (*run)(std::size_t steps);
};

const std::array<scene_entry, 8> all_scenes{{
    {"hydrostatic", 10, "water column settling in a tank, 1 cm, PCISPH (scenes::hydrostatic_column)",
     run_default_scene<ps::scenes::hydrostatic_column>},
    {"dam_break", 10, "Martin & Moyce dam break, a = 0.1 m at 1 cm, PCISPH (scenes::dam_break)", run_default_scene<ps::scenes::dam_break>},
    {"ink", 30, "Clavet ink sheet on a tilted canvas with stamping and a drag, 1 mm", run_ink},
    {"viscoelastic", 15, "Figure 5 blobs: Pollock binder, viscous, thin; implicit viscosity + von Mises, 6 mm", run_viscoelastic},
    {"drop_on_paper", 30, "two watercolour drops on paper: Fick diffusion + Lucas-Washburn absorption, 1 mm", run_drop_on_paper},
    {"pollock", 20, "Figure 6: three nozzles pour and drip acrylic onto canvas, 2.5 mm (scenes::pollock)", run_pollock},
    {"flower", 10, "Figure 7: watercolour flower from its mask on absorbent paper, 0.5 mm (scenes::flower)", run_flower},
    {"logo", 10, "Figure 8: PSPH letters fall into solvent over paper, 1.6 mm (scenes::logo_into_solvent)", run_logo},
}};

// --- the hash file: lines "scene precision steps 0xhash", '#' starts a comment ---------------------------
struct hash_line {
  std::string scene, precision;
  std::size_t steps = 0;
  std::uint64_t hash = 0;
};

std::optional<hash_line> parse_hash_line(const std::string& line) {
  if (line.empty() || line[0] == '#') return std::nullopt;
  std::istringstream in(line);
  hash_line h;
  std::string hex;
  if (!(in >> h.scene >> h.precision >> h.steps >> hex)) return std::nullopt;
  try {
    h.hash = std::stoull(hex, nullptr, 16);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  return h;
}

std::vector<std::string> read_lines(const std::string& path) {
  std::vector<std::string> lines;
  std::ifstream in(path);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

std::optional<std::uint64_t> committed_hash(const std::vector<std::string>& lines, std::string_view scene, std::size_t steps) {
  for (const std::string& l : lines)
    if (const auto h = parse_hash_line(l); h && h->scene == scene && h->precision == precision_name && h->steps == steps) return h->hash;
  return std::nullopt;
}

std::string format_line(std::string_view scene, std::size_t steps, std::uint64_t hash) {
  return fmt::format("{} {} {} {:#018x}", scene, precision_name, steps, hash);
}

// Adds or replaces the line of (scene, precision, steps); keeps every other line as it was.
bool write_hash(const std::string& path, std::string_view scene, std::size_t steps, std::uint64_t hash) {
  std::vector<std::string> lines = read_lines(path);
  bool replaced = false;
  for (std::string& l : lines)
    if (const auto h = parse_hash_line(l); h && h->scene == scene && h->precision == precision_name && h->steps == steps) {
      l = format_line(scene, steps, hash);
      replaced = true;
    }
  if (!replaced) lines.push_back(format_line(scene, steps, hash));
  std::ofstream out(path, std::ios::trunc);
  for (const std::string& l : lines) out << l << '\n';
  return static_cast<bool>(out);
}

void usage(std::FILE* to) {
  fmt::print(
      to,
      "usage: scene_runner --scene NAME|all [--threads 1,2] [--steps N] [--validate-hash] [--write-hash] [--hash-file PATH] [--verbose]\n"
      "       scene_runner --list\n");
}

}  // namespace

int main(int argc, char** argv) try {
  std::string scene_arg, hash_file = default_hash_file;
  std::vector<std::size_t> threads;
  std::optional<std::size_t> steps_arg;
  bool validate = false, write = false, list = false;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(fmt::format("{} needs a value", a));
      return argv[++i];
    };
    if (a == "--scene")
      scene_arg = value();
    else if (a == "--threads")
      threads = paintsph_bench::parse_thread_counts(value());
    else if (a == "--steps")
      steps_arg = static_cast<std::size_t>(std::stoul(value()));
    else if (a == "--hash-file")
      hash_file = value();
    else if (a == "--validate-hash")
      validate = true;
    else if (a == "--write-hash")
      write = true;
    else if (a == "--list")
      list = true;
    else if (a == "--verbose")
      verbose = true;
    else if (a == "--help" || a == "-h") {
      usage(stdout);
      return 0;
    } else {
      usage(stderr);
      return 2;
    }
  }
  if (list) {
    for (const scene_entry& e : all_scenes) fmt::print("{:<14} {:>4} steps  {}\n", e.name, e.steps, e.about);
    return 0;
  }
  std::vector<const scene_entry*> selected;
  for (const scene_entry& e : all_scenes)
    if (scene_arg == "all" || scene_arg == e.name) selected.push_back(&e);
  if (selected.empty()) {
    fmt::print(stderr, "scene_runner: unknown scene '{}' (see --list)\n", scene_arg);
    usage(stderr);
    return 2;
  }
  if (steps_arg && *steps_arg == 0) {
    fmt::print(stderr, "scene_runner: --steps must be at least 1\n");
    return 2;
  }
  if (threads.empty())
    for (std::size_t t = 1; t <= std::max(1U, std::thread::hardware_concurrency()); ++t) threads.push_back(t);

  const std::vector<std::string> committed = read_lines(hash_file);
  if (validate && committed.empty()) {
    fmt::print(stderr, "scene_runner: cannot read the hash file {}\n", hash_file);
    return 1;
  }
  int status = 0;
  fmt::print("scene,precision,threads,steps,particles,wall_s,steps_per_second,substeps,hash\n");
  std::fflush(stdout);
  for (const scene_entry* e : selected) {
    const std::size_t steps = steps_arg.value_or(e->steps);
    std::vector<std::uint64_t> hashes;
    for (const std::size_t t : threads) {
      const tbb::global_control gc(tbb::global_control::max_allowed_parallelism, t);
      const run_result r = e->run(steps);
      hashes.push_back(r.hash);
      fmt::print("{},{},{},{},{},{:.3f},{:.2f},{},{:#018x}\n", e->name, precision_name, t, steps, r.particles, r.wall_s,
                 static_cast<double>(steps) / std::max(r.wall_s, 1e-9), r.substeps, r.hash);
      std::fflush(stdout);
      if (r.non_finite > 0)
        fmt::print(stderr, "scene_runner: {} ({} threads): {} of {} steps reported a non-finite state (rolled back)\n", e->name, t,
                   r.non_finite, steps);
    }
    const bool agree = std::all_of(hashes.begin(), hashes.end(), [&](std::uint64_t h) { return h == hashes.front(); });
    if (!agree) {
      fmt::print(stderr, "scene_runner: {} ({}, {} steps): the hash differs between thread counts:", e->name, precision_name, steps);
      for (std::size_t k = 0; k < threads.size(); ++k) fmt::print(stderr, " {} threads {:#018x};", threads[k], hashes[k]);
      fmt::print(stderr, " results must be bitwise identical for any thread count\n");
      status = 1;
    }
    if (validate) {
      const auto want = committed_hash(committed, e->name, steps);
      if (!want) {
        fmt::print(stderr, "scene_runner: no committed hash for {} {} {} steps in {}; add one with --write-hash\n", e->name, precision_name,
                   steps, hash_file);
        status = 1;
      } else {
        for (std::size_t k = 0; k < threads.size(); ++k)
          if (hashes[k] != *want) {
            fmt::print(stderr,
                       "scene_runner: hash mismatch for {} ({}, {} steps, {} threads): got {:#018x}, committed {:#018x} in {}.\n"
                       "  The results changed. If the change is intended (physics, defaults, scene), regenerate with\n"
                       "  scene_runner --scene {} --steps {} --threads 1,2 --write-hash\n",
                       e->name, precision_name, steps, threads[k], hashes[k], *want, hash_file, e->name, steps);
            status = 1;
          }
      }
    }
    if (write) {
      if (!agree) {
        fmt::print(stderr, "scene_runner: not writing the hash of {}: the thread counts disagree\n", e->name);
        status = 1;
      } else if (!write_hash(hash_file, e->name, steps, hashes.front())) {
        fmt::print(stderr, "scene_runner: cannot write {}\n", hash_file);
        status = 1;
      } else {
        fmt::print(stderr, "scene_runner: wrote {} to {}\n", format_line(e->name, steps, hashes.front()), hash_file);
      }
    }
  }
  return status;
} catch (const std::exception& e) {
  fmt::print(stderr, "scene_runner: {}\n", e.what());
  return 2;
}
