// dam_break_bench: PCISPH against WCSPH on the validated 3D dam break (scenes::dam_break), as CSV.
//
// The column keeps a = 0.1 m, 2a high, depth 0.1 m; the spacing s sets N = a * 2a * depth / s^3. Each
// run warms up for --warmup s (default 0.02) and then times --seconds s (default 0.05) of simulated time,
// each solver with its own adaptive sub-steps (PCISPH: CFL and force limits; WCSPH: also the acoustic
// limit dt <= cfl * h / c).
//
//   dam_break_bench [--sizes 25k,100k,400k] [--threads 1,2] [--solvers pcisph,dfsph,wcsph20,wcsph40]
//                   [--eta 0.01] [--warmup s] [--seconds s] [--force-factor f]
// --force-factor: simulation_settings::force_factor (the force limit dt <= f sqrt(h / |a|_max); default the library's).
// Columns: solver,param,N,threads,ms_per_substep,substeps,ms_per_simulated_second,iterations_per_substep,
//          max_density_error,mean_density_error,cpu_ms_per_substep,cpu_ms_per_simulated_second, and the wall ms per
//          sub-step of the stages (step_report::times): neighbors,density,viscosity,pressure,integrate,other
// param: eta for PCISPH, the density tolerance for DFSPH (its defaults), the speed of sound c (m/s) for WCSPH. Density errors are over the
// timed sub-steps: the largest compression of any particle, and the largest per-sub-step mean compression. cpu_*: process CPU time over all
// threads (std::clock); on a loaded machine wall time includes other people's work, and CPU time is the program's own cost.

#include <paintsph/paintsph.hpp>
#include <paintsph/pressure/dfsph.hpp>
#include <paintsph/pressure/wcsph.hpp>
#include "scenes/scenes.hpp"

#include <tbb/global_control.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "../common/dam_break_case.hpp"

namespace ps = paintsph;
using ps::real;

namespace {

using pcisph_policies = ps::policies<ps::neighbor::uniform_grid, ps::pressure::pcisph>;
using wcsph_policies = ps::policies<ps::neighbor::uniform_grid, ps::pressure::wcsph>;
using dfsph_policies = ps::policies<ps::neighbor::uniform_grid, ps::pressure::dfsph>;

struct options {
  std::vector<std::size_t> sizes{25000, 100000, 400000};
  std::vector<std::size_t> threads{1, 2};
  std::vector<std::string> solvers{"pcisph", "wcsph20", "wcsph40"};
  double eta = 0.01, warmup = 0.02, seconds = 0.05;
  double force_factor = static_cast<double>(ps::simulation_settings{}.force_factor);
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::size_t parse_count(const std::string& s) {
  std::size_t mult = 1;
  std::string digits = s;
  if (!digits.empty() && (digits.back() == 'k' || digits.back() == 'K')) {
    mult = 1000;
    digits.pop_back();
  }
  return static_cast<std::size_t>(std::stoul(digits)) * mult;
}

// Names of the flags any of the reports set, as ",flag+flag" (empty when none).
std::string flag_names(const ps::step_report& a, const ps::step_report& b) {
  std::string out;
  const auto add = [&](bool on, const char* name) {
    if (!on) return;
    // Appended piecewise: g++ 12 reports a false -Wrestrict for the temporary string of `"," + std::string(name)`.
    out += out.empty() ? ',' : '+';
    out += name;
  };
  add(a.pressure_not_converged || b.pressure_not_converged, "pressure_not_converged");
  add(a.non_finite_state || b.non_finite_state, "non_finite_state");
  add(a.particles_left_domain || b.particles_left_domain, "particles_left_domain");
  add(a.dt_at_minimum || b.dt_at_minimum, "dt_at_minimum");
  add(a.frame_incomplete || b.frame_incomplete, "frame_incomplete");
  return out;
}

template <class P>
void run(const std::string& solver, double param, std::size_t target, std::size_t threads, const options& o,
         const typename P::pressure_type::settings_type& ps_settings) {
  ps::simulation_settings settings;
  settings.force_factor = static_cast<real>(o.force_factor);
  auto sim = paintsph_bench::build_dam_break<P>(target, settings, ps_settings);
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
  const auto w = sim.advance(static_cast<real>(o.warmup));
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  const auto r = sim.advance(static_cast<real>(o.seconds));
  const double wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  const double cpu_ms = 1e3 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  const double n = static_cast<double>(std::max<std::size_t>(r.substeps, 1));
  const double sim_s = static_cast<double>(r.simulated);
  // Wall ms per sub-step of the main stages (step_report::times); "other" is the rest of the call.
  const auto& st = r.times;
  const double other = st.total - st.neighbors - st.density - st.pressure - st.viscosity - st.integrate;
  fmt::print("{},{},{},{},{:.3f},{},{:.1f},{:.2f},{:.4f},{:.5f},{:.3f},{:.1f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f}{}\n", solver, param,
             sim.particles().size(), threads, wall_ms / n, r.substeps, sim_s > 0 ? wall_ms / sim_s : 0.0,
             static_cast<double>(r.pressure_iterations) / n, static_cast<double>(r.max_density_error),
             static_cast<double>(r.mean_density_error), cpu_ms / n, sim_s > 0 ? cpu_ms / sim_s : 0.0, 1e3 * st.neighbors / n,
             1e3 * st.density / n, 1e3 * st.viscosity / n, 1e3 * st.pressure / n, 1e3 * st.integrate / n, 1e3 * other / n,
             flag_names(r, w));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    options o;
    for (int i = 1; i + 1 < argc; i += 2) {
      const std::string_view a = argv[i];
      const std::string v = argv[i + 1];
      if (a == "--sizes") {
        o.sizes.clear();
        for (const auto& s : split(v)) o.sizes.push_back(parse_count(s));
      } else if (a == "--threads") {
        o.threads.clear();
        for (const auto& s : split(v)) o.threads.push_back(parse_count(s));
      } else if (a == "--solvers") {
        o.solvers = split(v);
      } else if (a == "--eta") {
        o.eta = std::stod(v);
      } else if (a == "--force-factor") {
        o.force_factor = std::stod(v);
      } else if (a == "--warmup") {
        o.warmup = std::stod(v);
      } else if (a == "--seconds") {
        o.seconds = std::stod(v);
      } else {
        fmt::print(stderr, "dam_break_bench: unknown flag {}\n", a);
        return 2;
      }
    }
    fmt::print(
        "solver,param,N,threads,ms_per_substep,substeps,ms_per_simulated_second,iterations_per_substep,max_density_error,"
        "mean_density_error,cpu_ms_per_substep,cpu_ms_per_simulated_second,neighbors_ms,density_ms,viscosity_ms,pressure_ms,"
        "integrate_ms,other_ms\n");
    for (const std::size_t n : o.sizes)
      for (const auto& solver : o.solvers)
        for (const std::size_t t : o.threads) {
          if (solver == "pcisph") {
            ps::pressure::pcisph::settings_type s;
            s.tolerance = static_cast<real>(o.eta);
            run<pcisph_policies>(solver, o.eta, n, t, o, s);
          } else if (solver == "dfsph") {
            ps::pressure::dfsph::settings_type s;
            run<dfsph_policies>(solver, static_cast<double>(s.tolerance), n, t, o, s);
          } else if (solver.rfind("wcsph", 0) == 0) {
            ps::pressure::wcsph::settings_type s;
            s.speed_of_sound = static_cast<real>(std::stod(solver.substr(5)));
            run<wcsph_policies>("wcsph", static_cast<double>(s.speed_of_sound), n, t, o, s);
          } else {
            fmt::print(stderr, "dam_break_bench: unknown solver {} (pcisph, dfsph, wcsph<c>)\n", solver);
            return 2;
          }
        }
    return 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "dam_break_bench: {}\n", e.what());
    return 1;
  }
}
