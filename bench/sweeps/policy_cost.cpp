// Cost of each policy slot (issue 10, "Policies"): the price of every real policy against `none`, and the
// price of a policy switched on in a scene that does not use it (unused modules should cost nothing).
//
// Scene: the geometry of scenes::dam_break (column a = 0.1 m wide, 2a high, 0.1 m deep, in its 0.9 m tank with
// 3-layer walls) at spacing 1 cm: 2,000 fluid particles; PCISPH (default settings); fixed sub-step 5e-4 s, below
// every policy's own limit here, so all variants take the same sub-steps. Each sample builds the scene (not
// timed), takes 5 untimed sub-steps, then times `substeps` sub-steps (200; 80 with --quick) with std::clock
// (process CPU time, all threads) and steady_clock (wall). Scenes (the material is the only difference):
//   water    nu = 1e-4 m^2/s, no pigment, no elasticity, no paper
//   binder   water with mu_e = 10 m^2/s^2 (von Mises yield 0.1, decay 1 /s): what elasticity needs
//   pigment  K = 1, left half of the column c = 1, right half c = 0, D = 1e-5 m^2/s, omega_D = 1e-6
//   paper    water on a 2-layer sheet of paper (default paper_material) covering the tank floor, the column
//            raised by the sheet's 2 cm
// Variants: one slot changed from the all-`none` baseline of the same scene (viscosity none, elasticity none,
// diffusion none, absorption none). "needed": the scene uses the module (explicit and implicit viscosity in
// water, von_mises in binder, fick / curvature_fick in pigment, lucas_washburn in paper). "unused": the policy
// is on in plain water, which has nothing for it to do (von_mises with mu_e = 0, fick and curvature_fick with
// K = 0, lucas_washburn without paper). The binder baseline is the water baseline: under elasticity::none the
// two scenes are the same computation.
//
// The machine is shared and noisy, so repetitions are interleaved (rep 1 runs every variant, then rep 2, ...,
// in a rotated order) and each variant's ratio is taken against its baseline of the same repetition; the chart
// also compares the best-of-R CPU times (other processes only ever add time, so the minimum repeats best).
// CSV (one row per variant and repetition):
//   scene,slot,policy,use,rep,wall_ms_per_substep,cpu_ms_per_substep,wall_ms_per_sim_s,substeps,N,N_boundary,threads,
//   ratio_wall,ratio_cpu,absorbed,contacts
//   (absorbed: particles absorbed in the timed sub-steps; contacts: lucas_washburn's liquid particles in contact with
//   absorbing paper in the last sub-step, which shows the policy had work to do)
//   policy_cost [--quick] [--out FILE.csv] [--threads N] [--reps R]   (defaults out/policy_cost.csv, 1 thread,
//   R = 7, 6 with --quick). Chart: python3 bench/plots/policy_cost.py <csv folder> docs/images/
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include <fmt/format.h>
#include <fmt/os.h>
#include <tbb/global_control.h>

#include <paintsph/paintsph.hpp>
#include "scenes/scenes.hpp"

namespace ps = paintsph;
using ps::real;
using ps::vec3;

namespace {

constexpr real dt = real(5e-4);

enum class scene { water, binder, pigment, paper };
const char* scene_name(scene s) {
  switch (s) {
    case scene::water:
      return "water";
    case scene::binder:
      return "binder";
    case scene::pigment:
      return "pigment";
    case scene::paper:
      return "paper";
  }
  return "?";
}

struct sample {
  double wall_ms = 0, cpu_ms = 0;
  std::size_t substeps = 0, n = 0, n_boundary = 0, absorbed = 0, contacts = 0;
};

template <class V, class E, class D, class A>
using pol = ps::policies<ps::neighbor::uniform_grid, ps::pressure::pcisph, V, E, D, A>;

template <class P>
sample run(scene sc, int substeps) {
  const ps::scenes::dam_break db;  // spacing 1 cm, a = 0.1 m
  const real s = db.spacing;
  const ps::aabb tank = db.tank();
  ps::fluid_material m;
  m.kinematic_viscosity = db.viscosity;
  ps::simulation_settings st;
  st.spacing = s;
  st.fixed_dt = dt;
  ps::simulation_builder<P> b;
  b.settings(st).add_wall(ps::shapes::container(tank.lo, tank.hi, db.wall_layers * s));
  const real lift = sc == scene::paper ? 2 * s : real(0);
  const vec3 lo(0, lift, 0), hi(db.a, 2 * db.a + lift, db.depth);
  if (sc == scene::binder) {
    m.elasticity = real(10);
    m.yield_strain = real(0.1);
    m.elastic_decay = real(1);
  }
  if (sc == scene::pigment) {
    m.diffusivity = real(1e-5);
    m.diffusivity_weight = real(1e-6);
    ps::fluid_material clean = m;
    m.concentrations = {real(1)};
    clean.concentrations = {real(0)};
    clean.name = "clean water";
    b.pigments(1)
        .add_fluid(m, ps::shapes::box(lo, vec3(db.a / 2, hi.y(), hi.z())))
        .add_fluid(clean, ps::shapes::box(vec3(db.a / 2, lo.y(), lo.z()), hi));
  } else {
    b.pigments(0).add_fluid(m, ps::shapes::box(lo, hi));
  }
  if (sc == scene::paper) b.add_paper(ps::paper_material{}, ps::shapes::box(vec3(0, 0, 0), vec3(tank.hi.x(), lift, tank.hi.z())));
  auto sim = b.build();
  sample out;
  out.n = sim.particles().size();
  out.n_boundary = sim.boundary().size();
  sim.advance(5 * dt);
  const std::clock_t c0 = std::clock();
  const auto w0 = std::chrono::steady_clock::now();
  while (out.substeps < static_cast<std::size_t>(substeps)) {
    const auto r = sim.advance(10 * dt);
    out.substeps += r.substeps;
    out.absorbed += r.absorbed;
    if (r.substeps == 0) break;
  }
  const auto w1 = std::chrono::steady_clock::now();
  const std::clock_t c1 = std::clock();
  out.wall_ms = std::chrono::duration<double, std::milli>(w1 - w0).count();
  out.cpu_ms = 1000.0 * static_cast<double>(c1 - c0) / CLOCKS_PER_SEC;
  if constexpr (std::is_same_v<typename P::absorption_type, ps::absorption::lucas_washburn>)
    out.contacts = sim.absorption_policy().statistics().contacts;
  return out;
}

struct variant {
  scene sc;
  const char* slot;
  const char* policy;
  const char* use;  // "baseline", "needed" or "unused"
  int baseline;     // index of the baseline variant of the same scene
  std::function<sample(scene, int)> fn;
};

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::filesystem::path path = "out/policy_cost.csv";
  int threads = 1, reps = 0;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--quick") == 0)
      quick = true;
    else if (std::strcmp(argv[a], "--out") == 0 && a + 1 < argc)
      path = argv[++a];
    else if (std::strcmp(argv[a], "--threads") == 0 && a + 1 < argc)
      threads = std::max(1, std::atoi(argv[++a]));
    else if (std::strcmp(argv[a], "--reps") == 0 && a + 1 < argc)
      reps = std::max(1, std::atoi(argv[++a]));
    else {
      fmt::print(stderr, "usage: policy_cost [--quick] [--out FILE.csv] [--threads N] [--reps R]\n");
      return 2;
    }
  }
  if (reps == 0) reps = quick ? 6 : 7;
  const int substeps = quick ? 80 : 200;
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));

  using vnone = ps::viscosity::none;
  using enone = ps::elasticity::none;
  using dnone = ps::diffusion::none;
  using anone = ps::absorption::none;
  using vexp = ps::viscosity::explicit_laplacian;
  using vimp = ps::viscosity::implicit;
  using vm = ps::elasticity::von_mises;
  using fk = ps::diffusion::fick;
  using cf = ps::diffusion::curvature_fick;
  using lw = ps::absorption::lucas_washburn;
  const std::vector<variant> vs{
      {scene::water, "all", "none", "baseline", 0, run<pol<vnone, enone, dnone, anone>>},
      {scene::water, "viscosity", "explicit_laplacian", "needed", 0, run<pol<vexp, enone, dnone, anone>>},
      {scene::water, "viscosity", "implicit", "needed", 0, run<pol<vimp, enone, dnone, anone>>},
      {scene::binder, "elasticity", "von_mises", "needed", 0, run<pol<vnone, vm, dnone, anone>>},
      {scene::water, "elasticity", "von_mises", "unused", 0, run<pol<vnone, vm, dnone, anone>>},
      {scene::water, "diffusion", "fick", "unused", 0, run<pol<vnone, enone, fk, anone>>},
      {scene::water, "diffusion", "curvature_fick", "unused", 0, run<pol<vnone, enone, cf, anone>>},
      {scene::water, "absorption", "lucas_washburn", "unused", 0, run<pol<vnone, enone, dnone, lw>>},
      {scene::pigment, "all", "none", "baseline", 8, run<pol<vnone, enone, dnone, anone>>},
      {scene::pigment, "diffusion", "fick", "needed", 8, run<pol<vnone, enone, fk, anone>>},
      {scene::pigment, "diffusion", "curvature_fick", "needed", 8, run<pol<vnone, enone, cf, anone>>},
      {scene::paper, "all", "none", "baseline", 11, run<pol<vnone, enone, dnone, anone>>},
      {scene::paper, "absorption", "lucas_washburn", "needed", 11, run<pol<vnone, enone, dnone, lw>>},
  };

  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  auto csv = fmt::output_file(path.string());
  const std::string header =
      "scene,slot,policy,use,rep,wall_ms_per_substep,cpu_ms_per_substep,wall_ms_per_sim_s,substeps,N,N_boundary,threads,ratio_wall,ratio_"
      "cpu,absorbed,contacts";
  csv.print("{}\n", header);
  fmt::print("{}\n", header);
  const std::size_t nv = vs.size();
  for (int rep = 0; rep < reps; ++rep) {
    std::vector<sample> res(nv);
    for (std::size_t q = 0; q < nv; ++q) {
      const std::size_t i = (q + static_cast<std::size_t>(rep) * 5) % nv;  // rotate the order between repetitions
      res[i] = vs[i].fn(vs[i].sc, substeps);
    }
    for (std::size_t i = 0; i < nv; ++i) {
      const sample& r = res[i];
      const sample& b = res[static_cast<std::size_t>(vs[i].baseline)];
      const double ns = static_cast<double>(std::max<std::size_t>(r.substeps, 1));
      const double nb = static_cast<double>(std::max<std::size_t>(b.substeps, 1));
      const std::string row = fmt::format("{},{},{},{},{},{:.4f},{:.4f},{:.1f},{},{},{},{},{:.4f},{:.4f},{},{}", scene_name(vs[i].sc),
                                          vs[i].slot, vs[i].policy, vs[i].use, rep, r.wall_ms / ns, r.cpu_ms / ns,
                                          r.wall_ms / (ns * static_cast<double>(dt)), r.substeps, r.n, r.n_boundary, threads,
                                          (r.wall_ms / ns) / (b.wall_ms / nb), (r.cpu_ms / ns) / (b.cpu_ms / nb), r.absorbed, r.contacts);
      csv.print("{}\n", row);
      fmt::print("{}\n", row);
    }
    std::fflush(stdout);
  }
  fmt::print(stderr, "wrote {}\n", path.string());
  return 0;
}
