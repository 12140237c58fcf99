// Stability map of the viscoelastic policies (reference/validation.md, "Time-step limits").
//
// Scene: a cube of liquid (8 x 8 x 8 particles, spacing 5 mm) dropped 1 cm into a container. Each run uses
// a fixed sub-step dt = k * dt_limit, k in {0.25, 0.5, 1, 1.5, 2, 4, 8, 16, 32} (dt <= 0.02 s), for 0.15 s or
// 400 sub-steps (whichever first), and records whether it failed:
//   non_finite   the state became NaN/inf (advance() rolled back and flagged it)
//   energy       kinetic energy above 1.5 x (initial kinetic + released potential energy): energy was created
//   density      largest compression (PCISPH max density error) above 0.1
//   penetration  a particle crossed the container floor or walls
// Sweep "viscosity": dt_limit = dt_factor h^2 / nu (the explicit viscous limit, dt_factor = 0.05), nu in {0.001 .. 0.3} m^2/s,
// no elasticity. Sweep "elasticity": dt_limit = 0.25 h / sqrt(mu_e) (the elastic limit of von_mises), mu_e in
// {1 .. 3000} m^2/s^2, nu = 1e-3 m^2/s, von Mises binder (yield 0.1, decay 1/s). Both sweeps run with
// explicit and with implicit viscosity. The adaptive sub-step of the same scene is run too (mode
// "adaptive", k = its median sub-step / dt_limit, with its own stable flag), for the chart's marker.
//
// Cost columns (the measurement loop included: energy and position checks after every advance()): wall ms per
// simulated second and per sub-step, with the particle count N and the thread count.
//
//   stability_sweep [--quick] [--out FILE.csv]   (default out/stability_sweep.csv; a bare FILE.csv works too);
//   prints the CSV as well. --quick: k in {0.5, 1, 2, 4, 16}, nu in {0.001, 0.08, 0.3}, mu_e in {1, 100, 1000}
//   (same columns, about half the runs). The chart: python3 bench/plots/stability.py out.csv docs/images/
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/os.h>

#include <tbb/info.h>
#include <paintsph/paintsph.hpp>

#include "../common/sweep_common.hpp"
#include "scenes/scenes.hpp"

namespace ps = paintsph;
using ps::real;
using ps::vec3;

namespace {

constexpr real s = real(0.005);
constexpr real h = 2 * s;
constexpr real cube = 8 * s;
constexpr real drop = real(0.01);

struct outcome {
  bool stable = true;
  std::string reason = "-";
  std::size_t steps = 0;
  double simulated = 0, energy_ratio = 0, max_density_error = 0, median_dt = 0;
  double wall_ms = 0;  ///< the run's wall time, ms
  std::size_t n = 0;   ///< fluid particles
};

template <class Viscosity>
outcome run(const ps::fluid_material& mat, real fixed_dt) {
  using pol = ps::policies<ps::neighbor::uniform_grid, ps::pressure::pcisph, Viscosity, ps::elasticity::von_mises>;
  ps::simulation_settings st;
  st.spacing = s;
  st.fixed_dt = fixed_dt;
  st.max_dt = real(0.004);
  st.max_substeps = 400;
  const real box = real(0.08);
  auto sim = ps::simulation_builder<pol>{}
                 .settings(st)
                 .add_fluid(mat, ps::shapes::box(vec3(box / 2 - cube / 2, drop, box / 2 - cube / 2),
                                                 vec3(box / 2 + cube / 2, drop + cube, box / 2 + cube / 2)))
                 .add_wall(ps::shapes::container(vec3(0, 0, 0), vec3(box, real(0.08), box), 3 * s))
                 .build();
  auto energy = [&] {
    const auto m = sim.particles().masses();  // spans change when the simulation reorders its particles
    double ke = 0, pe = 0;
    const auto x = sim.particles().positions();
    const auto v = sim.particles().velocities();
    for (std::size_t i = 0; i < x.size(); ++i) {
      ke += 0.5 * static_cast<double>(m[i]) * static_cast<double>(v[i].squaredNorm());
      pe += static_cast<double>(m[i]) * 9.81 * static_cast<double>(x[i].y());
    }
    return std::pair{ke, pe};
  };
  const auto [ke0, pe0] = energy();
  double pe_min = 0;
  const auto m = sim.particles().masses();
  for (std::size_t i = 0; i < m.size(); ++i) pe_min += static_cast<double>(m[i]) * 9.81 * static_cast<double>(s / 2);
  const double budget = ke0 + (pe0 - pe_min);
  outcome o;
  o.n = sim.particles().size();
  const paintsph_bench::stopwatch clock;
  std::vector<double> dts;
  const real t_end = real(0.15), frame = real(0.01);
  while (sim.time() < t_end - real(1e-6) && o.steps < 400) {
    const auto r = sim.advance(fixed_dt > 0 ? std::min(frame, fixed_dt * real(10)) : frame);
    o.steps += r.substeps;
    if (r.substeps > 0) dts.push_back(static_cast<double>(r.simulated) / static_cast<double>(r.substeps));
    o.max_density_error = std::max(o.max_density_error, static_cast<double>(r.max_density_error));
    if (r.non_finite_state) {
      o.stable = false;
      o.reason = "non_finite";
      break;
    }
    const auto [ke, pe] = energy();
    o.energy_ratio = std::max(o.energy_ratio, ke / budget);
    if (ke > 1.5 * budget) {
      o.stable = false;
      o.reason = "energy";
      break;
    }
    if (o.max_density_error > 0.1) {
      o.stable = false;
      o.reason = "density";
      break;
    }
    bool out = false;
    for (const auto& p : sim.particles().positions())
      if (p.y() < -s / 2 || p.x() < -s / 2 || p.z() < -s / 2 || p.x() > box + s / 2 || p.z() > box + s / 2) out = true;
    if (out) {
      o.stable = false;
      o.reason = "penetration";
      break;
    }
  }
  o.wall_ms = clock.wall_ms();
  o.simulated = static_cast<double>(sim.time());
  if (!dts.empty()) {
    std::sort(dts.begin(), dts.end());
    o.median_dt = dts[dts.size() / 2];
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::filesystem::path path = "out/stability_sweep.csv";
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--quick") == 0)
      quick = true;
    else if (std::strcmp(argv[a], "--out") == 0 && a + 1 < argc)
      path = argv[++a];
    else if (argv[a][0] != '-')
      path = argv[a];
    else {
      fmt::print(stderr, "usage: stability_sweep [--quick] [--out FILE.csv]\n");
      return 2;
    }
  }
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  auto csv = fmt::output_file(path.string());
  const std::string header =
      "sweep,policy,mode,nu,mu_e,dt_limit,k,dt,stable,reason,steps,simulated,energy_ratio,max_density_error,N,threads,"
      "ms_per_simulated_second,ms_per_substep";
  csv.print("{}\n", header);
  fmt::print("{}\n", header);
  std::vector<real> ks{real(0.25), real(0.5), real(1), real(1.5), real(2), real(4), real(8), real(16), real(32)};
  std::vector<real> nus{real(0.001), real(0.01), real(0.08), real(0.3)};
  std::vector<real> mus{real(1), real(10), real(100), real(1000), real(3000)};
  if (quick) {
    ks = {real(0.5), real(1), real(2), real(4), real(16)};
    nus = {real(0.001), real(0.08), real(0.3)};
    mus = {real(1), real(100), real(1000)};
  }

  auto emit = [&](const char* name, const char* pname, const char* mode, const ps::fluid_material& mat, real dt_limit, double k, double dt,
                  const outcome& o) {
    const std::string row = fmt::format(
        "{},{},{},{},{},{:.4e},{:.4f},{:.4e},{},{},{},{:.4f},{:.3f},{:.4f},{},{},{:.2f},{:.4f}", name, pname, mode,
        static_cast<double>(mat.kinematic_viscosity), static_cast<double>(mat.elasticity), static_cast<double>(dt_limit), k, dt,
        o.stable ? 1 : 0, o.reason, o.steps, o.simulated, o.energy_ratio, o.max_density_error, o.n, tbb::info::default_concurrency(),
        o.wall_ms / std::max(o.simulated, 1e-12), o.wall_ms / static_cast<double>(std::max<std::size_t>(o.steps, 1)));
    csv.print("{}\n", row);
    fmt::print("{}\n", row);
    std::fflush(stdout);
  };
  auto sweep = [&](const char* name, const ps::fluid_material& mat, real dt_limit) {
    for (int pol = 0; pol < 2; ++pol) {
      const char* pname = pol == 0 ? "explicit" : "implicit";
      // The adaptive step on the same scene: k is its median sub-step over dt_limit.
      const outcome adaptive = pol == 0 ? run<ps::viscosity::explicit_laplacian>(mat, 0) : run<ps::viscosity::implicit>(mat, 0);
      emit(name, pname, "adaptive", mat, dt_limit, adaptive.median_dt / static_cast<double>(dt_limit), adaptive.median_dt, adaptive);
      for (const real k : ks) {
        const real dt = k * dt_limit;
        if (dt > real(0.02)) continue;  // beyond any useful sub-step for this scene
        const outcome o = pol == 0 ? run<ps::viscosity::explicit_laplacian>(mat, dt) : run<ps::viscosity::implicit>(mat, dt);
        emit(name, pname, "fixed", mat, dt_limit, static_cast<double>(k), static_cast<double>(dt), o);
      }
    }
  };

  for (const real nu : nus) {
    ps::fluid_material m;
    m.name = "viscous";
    m.kinematic_viscosity = nu;
    sweep("viscosity", m, ps::viscosity::explicit_laplacian{}.settings.dt_factor * h * h / nu);
  }
  for (const real mu : mus) {
    ps::fluid_material m = ps::scenes::pollock_binder();
    m.kinematic_viscosity = real(0.001);
    m.elasticity = mu;
    sweep("elasticity", m, ps::elasticity::von_mises{}.settings.dt_factor * h / std::sqrt(mu));
  }
  // The paper's Pollock binder itself (nu = 0.08, mu_e = 1): dt_limit is the explicit viscous limit.
  sweep("pollock", ps::scenes::pollock_binder(),
        ps::viscosity::explicit_laplacian{}.settings.dt_factor * h * h / ps::scenes::pollock_binder().kinematic_viscosity);
  fmt::print(stderr, "wrote {}\n", path.string());
  return 0;
}
