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

#include <paintsph/paintsph.hpp>

#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "../common/scene_catalog.hpp"
#include "../common/thread_counts.hpp"

namespace ps = paintsph;

namespace {

constexpr std::string_view precision_name = ps::is_double_precision ? "double" : "float";

#ifdef PAINTSPH_SCENE_HASHES
constexpr const char* default_hash_file = PAINTSPH_SCENE_HASHES;
#else
constexpr const char* default_hash_file = "bench/scenes/scene_hashes.txt";
#endif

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

// Builds the scene and advances `steps` frames (each with the scene's own per-frame work, timed with it:
// emitting paint, releasing letters, stamping ink), then hashes the final state.
run_result run_scene(const paintsph_bench::scene_entry& e, std::size_t steps) {
  const std::unique_ptr<paintsph_bench::scene_run> run = e.make();
  run_result r;
  const auto t0 = clock_type::now();
  for (std::size_t s = 0; s < steps; ++s) {
    const ps::step_report rep = run->frame(s);
    r.substeps += rep.substeps;
    if (rep.non_finite_state) ++r.non_finite;
    if (verbose)
      fmt::print(stderr, "  step {:4}  t = {:.4f} s  {:4} sub-steps  dt {:.2e} .. {:.2e} s  {:6} particles{}{}{}{}\n", s + 1, run->time(),
                 rep.substeps, static_cast<double>(rep.dt_min), static_cast<double>(rep.dt_max), run->fluid_particles(),
                 rep.pressure_not_converged ? "  pressure_not_converged" : "", rep.particles_left_domain ? "  particles_left_domain" : "",
                 rep.dt_at_minimum ? "  dt_at_minimum" : "", rep.non_finite_state ? "  non_finite_state" : "");
  }
  r.wall_s = seconds_since(t0);
  r.particles = run->fluid_particles();
  r.hash = run->hash();
  return r;
}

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
    for (const paintsph_bench::scene_entry& e : paintsph_bench::all_scenes())
      fmt::print("{:<14} {:>4} steps  {}\n", e.name, e.steps, e.about);
    return 0;
  }
  std::vector<const paintsph_bench::scene_entry*> selected;
  for (const paintsph_bench::scene_entry& e : paintsph_bench::all_scenes())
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
  for (const paintsph_bench::scene_entry* e : selected) {
    const std::size_t steps = steps_arg.value_or(e->steps);
    std::vector<std::uint64_t> hashes;
    for (const std::size_t t : threads) {
      const tbb::global_control gc(tbb::global_control::max_allowed_parallelism, t);
      const run_result r = run_scene(*e, steps);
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
