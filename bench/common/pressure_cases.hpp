#pragma once
// The two known-answer pressure cases as the sweeps run them (bench/sweeps/pressure_sweep.cpp and
// resolution_sweep.cpp): the validated scenes (scenes::hydrostatic_column, scenes::dam_break) and their
// measurements (hydrostatic_column::measure, dam_break::compare_martin_moyce), timed with wall and CPU clocks.
#include <algorithm>
#include <cstddef>
#include <string>

#include <fmt/format.h>
#include <tbb/info.h>

#include "paintsph/paintsph.hpp"
#include "paintsph/pressure/dfsph.hpp"
#include "paintsph/pressure/wcsph.hpp"
#include "scenes/scenes.hpp"
#include "sweep_common.hpp"

namespace paintsph_bench {

namespace ps = paintsph;

using pcisph_policies = ps::policies<ps::neighbor::uniform_grid, ps::pressure::pcisph>;
using wcsph_policies = ps::policies<ps::neighbor::uniform_grid, ps::pressure::wcsph>;
using dfsph_policies = ps::policies<ps::neighbor::uniform_grid, ps::pressure::dfsph>;

/// CSV header of every pressure and resolution row (bench/plots/pressure.py and resolution.py read it).
inline constexpr const char* case_header =
    "case,method,parameter,spacing,N,threads,precision,ms_per_simulated_second,ms_per_substep,cpu_ms_per_simulated_second,"
    "cpu_ms_per_substep,substeps,simulated_s,iterations_per_substep,max_density_error,mean_density_error,error,error_kind,flags";

/// One run of one case: cost, solver statistics and the known-answer errors.
struct case_result {
  std::size_t n = 0, substeps = 0, iterations = 0;
  double simulated = 0, wall_ms = 0, cpu_ms = 0;
  double max_density_error = 0;   ///< see the case functions
  double mean_density_error = 0;  ///< see the case functions
  double error = 0, error2 = 0;   ///< hydrostatic: pressure RMS (error2 unused); dam break: front mean, max |deviation|
  std::string flags;              ///< any flag any advance() call set, '+'-joined ("" for none)

  void add(const ps::step_report& r) {
    substeps += r.substeps;
    iterations += r.pressure_iterations;
    simulated += static_cast<double>(r.simulated);
    const auto flag = [&](bool on, const char* name) {
      if (on && flags.find(name) == std::string::npos) flags += (flags.empty() ? "" : "+") + std::string(name);
    };
    flag(r.pressure_not_converged, "pressure_not_converged");
    flag(r.non_finite_state, "non_finite_state");
    flag(r.particles_left_domain, "particles_left_domain");
    flag(r.dt_at_minimum, "dt_at_minimum");
    flag(r.frame_incomplete, "frame_incomplete");
  }

  /// One CSV row (columns of case_header) with this run's cost and the given error.
  [[nodiscard]] std::string row(const std::string& case_name, const std::string& method, double parameter, double spacing, double err,
                                const std::string& error_kind) const {
    const double ns = static_cast<double>(std::max<std::size_t>(substeps, 1));
    const double sim_s = simulated > 0 ? simulated : 1;
    return fmt::format("{},{},{},{},{},{},{},{:.2f},{:.4f},{:.2f},{:.4f},{},{:.4f},{:.3f},{:.5e},{:.5e},{:.5e},{},{}", case_name, method,
                       parameter, spacing, n, tbb::info::default_concurrency(), precision_name(), wall_ms / sim_s, wall_ms / ns,
                       cpu_ms / sim_s, cpu_ms / ns, substeps, simulated, static_cast<double>(iterations) / ns, max_density_error,
                       mean_density_error, err, error_kind, flags);
  }
};

/// Pressure settings of each solver from the sweep's parameter (eta for PCISPH and DFSPH, c in m/s for WCSPH).
/// PCISPH: mean compression tolerance eta, max compression tolerance 10 eta (capped at 0.999; the defaults are 1% and 1%).
inline ps::pressure::pcisph::settings_type pcisph_settings(double eta) {
  ps::pressure::pcisph::settings_type s;
  s.tolerance = static_cast<ps::real>(eta);
  s.max_tolerance = static_cast<ps::real>(std::min(0.999, 10 * eta));
  return s;
}
/// DFSPH: mean compression tolerance eta, max compression tolerance 10 eta (capped at 1; the defaults are 0.1% and 1%),
/// divergence tolerance eta; the other settings are the defaults.
inline ps::pressure::dfsph::settings_type dfsph_settings(double eta) {
  ps::pressure::dfsph::settings_type s;
  s.tolerance = static_cast<ps::real>(eta);
  s.max_tolerance = static_cast<ps::real>(std::min(1.0, 10 * eta));
  s.divergence_tolerance = static_cast<ps::real>(eta);
  return s;
}
inline ps::pressure::wcsph::settings_type wcsph_settings(double c) {
  ps::pressure::wcsph::settings_type s;
  s.speed_of_sound = static_cast<ps::real>(c);
  return s;
}

/// Hydrostatic column (as tests/validation/hydrostatic_test.cpp: max_dt = 1 ms, frames of 0.1 s) settled for
/// `settle_s` s, then measured: error = RMS of the pressure error averaged over the last 1 s / rho0 g H; density errors = mean and max
/// compression of the settled column (densities recomputed at the final positions). Cost: the whole settling run.
template <class P>
case_result run_hydrostatic(double spacing, double settle_s, const typename P::pressure_type::settings_type& pressure) {
  ps::scenes::hydrostatic_column scene;
  scene.spacing = static_cast<ps::real>(spacing);
  ps::simulation_builder<P> b;
  ps::simulation_settings settings;
  settings.max_dt = ps::real(0.001);
  b.settings(settings);
  scene.configure(b);
  b.pressure(pressure);
  auto sim = b.build();
  case_result res;
  res.n = sim.particles().size();
  const int frames = static_cast<int>(std::lround(settle_s / 0.1));
  const stopwatch clock;
  // As the test: the last 1 s (at most the whole run) in 0.01 s frames, the pressure averaged over them.
  ps::scenes::hydrostatic_column::pressure_deviation average;
  for (int f = 0; f < frames; ++f) {
    const bool sample = f >= frames - 10;
    for (int k = 0; k < (sample ? 10 : 1); ++k) {
      res.add(sim.advance(ps::real(sample ? 0.01 : 0.1)));
      if (sample) average.add(scene, sim.particles());
    }
  }
  res.wall_ms = clock.wall_ms();
  res.cpu_ms = clock.cpu_ms();
  const auto e = scene.measure(sim, &average);
  res.error = e.pressure_rms;
  res.max_density_error = e.max_compression;
  res.mean_density_error = e.mean_compression;
  return res;
}

/// Dam break (as tests/validation/dam_break_test.cpp, adaptive dt) through the Martin & Moyce times (to
/// T = 5.685, t = 0.406 s): error = mean |front deviation|, error2 = max |front deviation| over the table;
/// density errors = largest compression of any particle in any sub-step, and the largest per-sub-step mean
/// compression. Cost: the whole run.
template <class P>
case_result run_dam_break(double spacing, const typename P::pressure_type::settings_type& pressure) {
  ps::scenes::dam_break scene;
  scene.spacing = static_cast<ps::real>(spacing);
  ps::simulation_builder<P> b;
  scene.configure(b);
  b.pressure(pressure);
  auto sim = b.build();
  case_result res;
  res.n = sim.particles().size();
  const stopwatch clock;
  const auto fe = scene.compare_martin_moyce(sim, [&](double, double, double, const ps::step_report& r) {
    res.add(r);
    res.max_density_error = std::max(res.max_density_error, static_cast<double>(r.max_density_error));
    res.mean_density_error = std::max(res.mean_density_error, static_cast<double>(r.mean_density_error));
  });
  res.wall_ms = clock.wall_ms();
  res.cpu_ms = clock.cpu_ms();
  res.error = fe.mean_abs;
  res.error2 = fe.max_abs;
  return res;
}

}  // namespace paintsph_bench
