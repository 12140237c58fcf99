// Thread scaling (issue 10): the cost of a sub-step at each thread count, against the particle count, and a
// check that every thread count computes the same bits.
//
// Scene: scenes::dam_break (default policies: uniform grid, PCISPH eta = 1%, explicit viscosity) at spacings
// 10, 5 and 3.3 mm (2,000 / 16,000 / 54,000 fluid particles; without --quick also 2.5 and 2 mm: 128,000 and
// 250,000). Each run builds the scene (not timed), advances 1/600 s frames (adaptive sub-steps) until it has
// taken `warm` sub-steps, then times frames until it has taken `timed` more (std::clock for the process's CPU
// time over all threads, steady_clock for wall time) and hashes the final state (core/state_hash.hpp).
// The adaptive step is deterministic, so every thread count takes the same sub-steps and must give the same
// hash; the program exits with status 1 if one does not.
//
// The machine is shared: repetitions are interleaved (rep 1 runs every thread count, then rep 2, ...) and
// each row carries the speed-up against the 1-thread run of the same repetition; the chart also uses the
// best-of-R wall time (other processes only ever add time).
//
// CSV: scene,spacing,N,N_boundary,threads,rep,substeps,wall_ms_per_substep,cpu_ms_per_substep,
//      speedup_same_rep,hash,simulated_s,wall_ms_per_simulated_second
//   thread_scaling [--quick] [--out FILE.csv] [--threads 1,2,...] [--reps R]
//   (default threads 1 .. max(2, hardware threads); R = 5, 3 with --quick)
//   Chart: python3 bench/plots/threads.py <csv folder> docs/images/
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <tbb/global_control.h>

#include <paintsph/core/state_hash.hpp>
#include <paintsph/paintsph.hpp>
#include "scenes/scenes.hpp"

#include "../common/sweep_common.hpp"
#include "../common/thread_counts.hpp"

namespace ps = paintsph;
using ps::real;

namespace {

struct run_result {
  std::size_t n = 0, n_boundary = 0, substeps = 0;
  double wall_ms = 0, cpu_ms = 0, simulated = 0;
  std::uint64_t hash = 0;
};

run_result run(real spacing, std::size_t threads, std::size_t warm, std::size_t timed) {
  const tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
  ps::scenes::dam_break scene;
  scene.spacing = spacing;
  ps::simulation_builder<> b;
  scene.configure(b);
  auto sim = b.build();
  run_result out;
  out.n = sim.particles().size();
  out.n_boundary = sim.boundary().size();
  const real frame = real(1.0 / 600.0);
  for (std::size_t done = 0; done < warm;) {
    const auto r = sim.advance(frame);
    if (r.substeps == 0) break;
    done += r.substeps;
  }
  const paintsph_bench::stopwatch clock;
  while (out.substeps < timed) {
    const auto r = sim.advance(frame);
    if (r.substeps == 0) break;
    out.substeps += r.substeps;
    out.simulated += static_cast<double>(r.simulated);
  }
  out.wall_ms = clock.wall_ms();
  out.cpu_ms = clock.cpu_ms();
  out.hash = ps::state_hash(sim);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    // Own flags first, the shared ones (--quick, --full, --out) through sweep_options.
    std::vector<char*> shared{argv[0]};
    std::vector<std::size_t> threads;
    int reps = 0;
    for (int a = 1; a < argc; ++a) {
      const std::string_view f = argv[a];
      if (f == "--threads" && a + 1 < argc) {
        threads = paintsph_bench::parse_thread_counts(argv[++a]);
      } else if (f == "--reps" && a + 1 < argc) {
        reps = std::atoi(argv[++a]);
        if (reps < 1 || reps > 100) throw std::invalid_argument(fmt::format("--reps: {} is not in [1, 100]", argv[a]));
      } else {
        shared.push_back(argv[a]);
      }
    }
    const auto opt = paintsph_bench::sweep_options::parse(static_cast<int>(shared.size()), shared.data(), "thread_scaling");
    if (threads.empty()) {
      const std::size_t hw = std::max(2u, std::thread::hardware_concurrency());
      for (std::size_t t = 1; t <= hw; ++t) threads.push_back(t);
    }
    if (threads.front() != 1) threads.insert(threads.begin(), 1);  // the speed-up's reference
    if (reps == 0) reps = opt.quick ? 3 : 5;
    std::vector<real> spacings{real(0.01), real(0.005), real(1.0 / 300.0)};
    if (!opt.quick) {
      spacings.push_back(real(0.0025));
      spacings.push_back(real(0.002));
    }
    paintsph_bench::csv_sink csv(opt.out,
                                 "scene,spacing,N,N_boundary,threads,rep,substeps,wall_ms_per_substep,cpu_ms_per_substep,speedup_same_rep,"
                                 "hash,simulated_s,wall_ms_per_simulated_second");
    bool same = true;
    for (const real s : spacings) {
      // Fewer sub-steps where each costs more: about 2 s of CPU per run at 1 thread.
      const double n_est = 2.0 * std::pow(0.1 / static_cast<double>(s), 3);
      const auto timed = static_cast<std::size_t>(std::clamp(2e6 / n_est, 10.0, 200.0) * (opt.quick ? 0.5 : 1.0));
      const std::size_t warm = 5;
      for (int rep = 0; rep < reps; ++rep) {
        double wall_1 = 0;
        std::uint64_t hash_1 = 0;
        for (const std::size_t t : threads) {
          const run_result r = run(s, t, warm, timed);
          const double per = static_cast<double>(std::max<std::size_t>(r.substeps, 1));
          if (t == 1) {
            wall_1 = r.wall_ms;
            hash_1 = r.hash;
          } else if (r.hash != hash_1) {
            fmt::print(stderr, "thread_scaling: spacing {} m, {} threads: hash {:016x} differs from 1 thread's {:016x}\n", s, t, r.hash,
                       hash_1);
            same = false;
          }
          csv.row(fmt::format("dam_break,{},{},{},{},{},{},{:.4f},{:.4f},{:.4f},{:016x},{:.6f},{:.1f}", s, r.n, r.n_boundary, t, rep,
                              r.substeps, r.wall_ms / per, r.cpu_ms / per, wall_1 / r.wall_ms, r.hash, r.simulated,
                              r.wall_ms / std::max(r.simulated, 1e-12)));
        }
      }
    }
    return same ? 0 : 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "thread_scaling: {}\n", e.what());
    return 2;
  }
}
