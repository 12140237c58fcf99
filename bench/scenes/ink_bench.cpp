// ink_bench: Clavet double density relaxation against PCISPH on the same ink-painting scene, as CSV.
//
// Scene: a square sheet of ink, two layers of particles at spacing 1 mm, on a canvas of wall particles,
// under the ink_painting example's gravity (2 m/s^2 into the canvas, 0.8 m/s^2 along it). Each method
// runs with its own adaptive sub-steps (Clavet: its stability limit; PCISPH: CFL and force limits)
// for a fixed simulated time after a short warm-up.
//
//   ink_bench [--particles N] [--seconds T] [--threads a,b,...] [--methods clavet,pcisph]
// Columns: method,threads,particles,substeps,simulated_s,wall_s,ms_per_step,steps_per_s,ms_per_simulated_s,cpu_ms_per_step
// (cpu_ms_per_step: process CPU time over all threads per sub-step; on a loaded machine wall time is
// not the program's own cost, and cpu / threads is what dedicated cores would take at best).

#include <paintsph/paintsph.hpp>

#include <tbb/global_control.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

namespace ps = paintsph;
using ps::real;
using ps::vec3;

namespace {
using clavet_policies = ps::policies<ps::neighbor::uniform_grid, ps::pressure::clavet_relaxation, ps::viscosity::clavet_impulses>;
using pcisph_policies = ps::policies<ps::neighbor::uniform_grid, ps::pressure::pcisph, ps::viscosity::explicit_laplacian>;

struct scene {
  ps::simulation_settings settings;
  ps::shape sheet, plate;
};

scene make_scene(std::size_t particles) {
  const real s = real(1e-3);
  const auto side = static_cast<std::size_t>(std::lround(std::sqrt(static_cast<double>(particles) / 2.0)));
  std::vector<vec3> pts;
  pts.reserve(side * side * 2);
  for (std::size_t l = 0; l < 2; ++l)
    for (std::size_t z = 0; z < side; ++z)
      for (std::size_t x = 0; x < side; ++x)
        pts.emplace_back((static_cast<real>(x) + real(0.5)) * s, (static_cast<real>(l) + real(0.5)) * s,
                         (static_cast<real>(z) + real(0.5)) * s);
  scene sc;
  const real w = static_cast<real>(side) * s, margin = 5 * s;
  sc.sheet = ps::shapes::points(std::move(pts), "ink sheet");
  const vec3 lo(-margin, -3 * s, -margin), hi(w + margin, 0, w + margin);
  sc.plate = ps::shapes::box(lo, hi);
  sc.settings.spacing = s;
  sc.settings.gravity = vec3(0, -2, real(0.8));
  sc.settings.domain = ps::aabb{lo - vec3::Constant(4 * s), hi + vec3(4 * s, 20 * s, 4 * s)};
  sc.settings.max_dt = real(1) / 240;
  return sc;
}

template <class Sim>
void run(const char* method, Sim& sim, std::size_t threads, real seconds) {
  const real frame = real(1) / 60;
  for (int f = 0; f < 3; ++f) (void)sim.advance(frame);  // warm-up: allocations, first reorder
  std::size_t substeps = 0;
  real simulated = 0;
  bool flags = false;
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  while (simulated < seconds - real(1e-6)) {
    const ps::step_report r = sim.advance(frame);
    substeps += r.substeps;
    simulated += r.simulated;
    flags = flags || r.non_finite_state;
    if (r.simulated <= 0) break;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  const double ms_step = 1e3 * wall / static_cast<double>(std::max<std::size_t>(substeps, 1));
  fmt::print("{},{},{},{},{:.4f},{:.3f},{:.3f},{:.1f},{:.1f},{:.3f}{}\n", method, threads, sim.particles().size(), substeps,
             static_cast<double>(simulated), wall, ms_step, 1e3 / ms_step, 1e3 * wall / static_cast<double>(simulated),
             1e3 * cpu / static_cast<double>(std::max<std::size_t>(substeps, 1)), flags ? ",non_finite" : "");
  std::fflush(stdout);
}

std::vector<std::size_t> parse_list(const std::string& s) {
  std::vector<std::size_t> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');) out.push_back(static_cast<std::size_t>(std::stoul(item)));
  return out;
}
}  // namespace

int main(int argc, char** argv) try {
  std::size_t particles = 50000;
  real seconds = real(0.25);
  std::vector<std::size_t> threads{1, 2};
  std::string methods = "clavet,pcisph";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string_view a = argv[i];
    if (a == "--particles")
      particles = static_cast<std::size_t>(std::stoul(argv[i + 1]));
    else if (a == "--seconds")
      seconds = static_cast<real>(std::stod(argv[i + 1]));
    else if (a == "--threads")
      threads = parse_list(argv[i + 1]);
    else if (a == "--methods")
      methods = argv[i + 1];
    else {
      fmt::print(stderr, "usage: ink_bench [--particles N] [--seconds T] [--threads a,b] [--methods clavet,pcisph]\n");
      return 2;
    }
  }
  const scene sc = make_scene(particles);
  fmt::print("method,threads,particles,substeps,simulated_s,wall_s,ms_per_step,steps_per_s,ms_per_simulated_s,cpu_ms_per_step\n");
  for (const std::size_t t : threads) {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, t);
    if (methods.find("clavet") != std::string::npos) {
      auto sim = ps::simulation_builder<clavet_policies>{}
                     .settings(sc.settings)
                     .add_wall(sc.plate)
                     .add_fluid(ps::fluid_material{}, sc.sheet)
                     .pressure({.stiffness = 10, .near_stiffness = 5})
                     .viscosity({.sigma = 50, .beta = real(0.5), .wall_drag = 60})
                     .build();
      run("clavet", sim, t, seconds);
    }
    if (methods.find("pcisph") != std::string::npos) {
      ps::fluid_material ink;
      ink.kinematic_viscosity = real(1e-5);
      auto sim = ps::simulation_builder<pcisph_policies>{}.settings(sc.settings).add_wall(sc.plate).add_fluid(ink, sc.sheet).build();
      run("pcisph", sim, t, seconds);
    }
  }
  return 0;
} catch (const std::exception& e) {
  fmt::print(stderr, "ink_bench: {}\n", e.what());
  return 1;
}
