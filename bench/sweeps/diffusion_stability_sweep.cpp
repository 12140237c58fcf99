// Stability map dt x D of the explicit pigment diffusion (issue 10, "Stability maps": dt x D).
//
// Both diffusion policies sub-cycle inside apply(): each sub-cycle is at most
//   dt_limit = min(dt_factor h^2 / D, 0.5 / max_i sum_j |b_ij D_ij|)
// (fick.hpp, curvature_fick.hpp; dt_factor = 0.1, the second term is half the monotonicity bound of
// pairwise.hpp), so a policy handed any flow step never runs past its limit. The map therefore sweeps the
// sub-cycle length itself: the same explicit update as the policy (pairwise.hpp's coefficients and Euler step
// for fick; the policy's curvature and update passes, copied here for K = 1, for curvature_fick) run at a
// fixed sub-cycle dt = k * dt_limit, k in {0.25 .. 8}, against D in {1e-6 .. 1e-2} m^2/s. For curvature_fick,
// D is D_max (max_diffusivity) and omega_D = 10 D_max h, so Eq. 8's D sits at the clamp D_max wherever the
// field is convex (the fastest, least stable case).
//
// Cloud: 16^3 particles, spacing 5 mm jittered +-0.25 s (h = 1 cm, as stability_sweep), static (no flow), the
// lists and densities the simulation computes (shared/cases/diffusion_fixture.hpp); K = 1 pigment, a step
// c = 1 for x < 0, c = 0 for x >= 0. Each run covers t_end = h^2 / D (the front spreads about 2 h), at least 50
// sub-cycles, and fails at the first sub-cycle with
//   non_finite     a NaN/inf concentration
//   negative       some c < -1e-5
//   max_principle  some c > 1 + 1e-5 (no new extrema: the exact solution stays in [0, 1])
//   conservation   |sum m c / sum m c0 - 1| > 1e-4
// Mode "adaptive" runs the real policy (default settings) with a flow step dt_flow = 1.4286e-3 s (the adaptive
// sub-step of stability_sweep's cube at this spacing, set by PCISPH's gravity limit 0.05 sqrt(h / |g|)); it takes n = ceil(dt_flow /
// dt_limit) sub-cycles, and k is its sub-cycle dt_flow / n over dt_limit (<= 1), with its own failure check: the chart's marker.
//
// Cost columns: wall ms (the failure check after every step included) per simulated second and per step (a
// sub-cycle in mode fixed, a flow step in mode adaptive).
//
//   diffusion_stability_sweep [--quick] [--out FILE.csv]   (default out/diffusion_stability.csv); prints the CSV too.
//   Chart: python3 bench/plots/stability.py <csv folder> docs/images/  (stability_diffusion.png)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/os.h>
#include <tbb/info.h>

#include "../common/sweep_common.hpp"
#include "cases/diffusion_fixture.hpp"
#include "paintsph/diffusion/curvature_fick.hpp"
#include "paintsph/diffusion/fick.hpp"
#include "paintsph/diffusion/pairwise.hpp"

using paintsph_test::diffusion_cloud;
namespace ps = paintsph;
using ps::real;
using ps::vec3;

namespace {

constexpr real s = real(0.005);
constexpr int n_side = 16;
constexpr double dt_flow = 1.4286e-3;  // s, the flow sub-step the adaptive marker assumes

std::unique_ptr<diffusion_cloud> make_cloud(double d, bool curvature) {
  auto cl = std::make_unique<diffusion_cloud>(s, 1);
  ps::fluid_material m;
  m.diffusivity = static_cast<real>(d);
  m.diffusivity_weight = curvature ? static_cast<real>(10 * d * 2 * static_cast<double>(s)) : real(0);
  cl->add_material(m);
  cl->fill(n_side, n_side, n_side, real(0.25), 23, [](const vec3&) { return std::uint16_t{0}; });
  cl->refresh();
  for (std::size_t i = 0; i < cl->fluid.size(); ++i) cl->fluid.concentration(i)[0] = cl->fluid.positions()[i].x() < 0 ? real(1) : real(0);
  return cl;
}

struct check {
  double total0 = 0;
  double c_min = 0, c_max = 1, drift = 0;
  std::string reason = "-";
  // Returns false (and sets reason) at the first failure.
  bool operator()(const diffusion_cloud& cl) {
    double lo = 1e30, hi = -1e30;
    for (std::size_t i = 0; i < cl.fluid.size(); ++i) {
      const double c = static_cast<double>(cl.fluid.concentration(i)[0]);
      if (!std::isfinite(c)) {
        reason = "non_finite";
        return false;
      }
      lo = std::min(lo, c);
      hi = std::max(hi, c);
    }
    c_min = std::min(c_min, lo);
    c_max = std::max(c_max, hi);
    drift = std::max(drift, std::abs(cl.total(0) / total0 - 1));
    if (lo < -1e-5)
      reason = "negative";
    else if (hi > 1 + 1e-5)
      reason = "max_principle";
    else if (drift > 1e-4)
      reason = "conservation";
    return reason == "-";
  }
};

// The explicit update of the policies at a fixed sub-cycle length (static particles: coefficients built once).
struct fick_probe {
  std::vector<real> coef, scratch;
  ps::diffusion::pair_scratch ps_;
  real limit = 0;
  const char* binding = "";
  explicit fick_probe(diffusion_cloud& cl) {
    auto ctx = cl.context(real(0));
    const real d = cl.materials[0].diffusivity;
    const real row = ps::diffusion::build_pair_coefficients(ctx, coef, true, ps_, [d](std::size_t, std::size_t) { return d; });
    const real h = cl.kernel.support();
    const real l1 = ps::diffusion::fick{}.settings.dt_factor * h * h / d, l2 = real(0.5) / row;
    limit = std::min(l1, l2);
    binding = l1 <= l2 ? "dt_factor" : "monotonicity";
  }
  void step(diffusion_cloud& cl, real dt) {
    auto c = cl.fluid.concentrations();
    scratch.resize(c.size());
    ps::diffusion::euler_step(cl.fluid_neighbors, coef, c, scratch, 1, dt);
    std::copy(scratch.begin(), scratch.end(), c.begin());
  }
};

struct curvature_probe {
  std::vector<real> coef, grad, kappa, scratch;
  ps::diffusion::pair_scratch ps_;
  real limit = 0, d_max = 0, omega = 0, g0 = 0;
  const char* binding = "";
  explicit curvature_probe(diffusion_cloud& cl) {
    auto ctx = cl.context(real(0));
    const ps::diffusion::curvature_fick::settings_type st;
    d_max = cl.materials[0].diffusivity;
    omega = cl.materials[0].diffusivity_weight;
    const real row_b = ps::diffusion::build_pair_coefficients(
        ctx, coef, st.renormalize, ps_, [](std::size_t, std::size_t) { return real(1); }, &grad);
    const real h = cl.kernel.support();
    g0 = st.gradient_floor / h;
    const real l1 = st.dt_factor * h * h / d_max, l2 = real(0.5) / (row_b * d_max);
    limit = std::min(l1, l2);
    binding = l1 <= l2 ? "dt_factor" : "monotonicity";
  }
  // curvature_fick's curvature_pass and update_pass for K = 1 (one material: omega_ij = omega).
  void step(diffusion_cloud& cl, real dt) {
    const auto c = cl.fluid.concentrations();
    const auto x = cl.fluid.positions();
    const auto& nl = cl.fluid_neighbors;
    const std::size_t n = cl.fluid.size();
    kappa.resize(n);
    scratch.resize(n);
    ps::parallel_for_each(n, [&](std::size_t i) {
      real lap = 0;
      vec3 g = vec3::Zero();
      for (std::uint32_t p = nl.offsets[i]; p < nl.offsets[i + 1]; ++p) {
        const std::size_t j = nl.indices[p];
        const real dc = c[i] - c[j];
        lap += coef[p] * dc;
        g -= (dc * grad[p]) * (x[i] - x[j]);
      }
      kappa[i] = -lap / std::max(g.norm(), g0);
    });
    ps::parallel_for_each(n, [&](std::size_t i) {
      real acc = 0;
      for (std::uint32_t p = nl.offsets[i]; p < nl.offsets[i + 1]; ++p) {
        const std::size_t j = nl.indices[p];
        const real d = std::clamp(real(0.5) * omega * (kappa[i] + kappa[j]), real(0), d_max);
        acc += coef[p] * d * (c[i] - c[j]);
      }
      scratch[i] = ps::diffusion::flush_tiny(c[i] + dt * acc);
    });
    std::copy(scratch.begin(), scratch.end(), c.begin());
  }
};

struct outcome {
  bool stable = true;
  std::string reason = "-";
  std::size_t steps = 0, subcycles = 0;
  double c_min = 0, c_max = 1, drift = 0;
  double wall_ms = 0, simulated = 0;  ///< the run's wall time (ms, the check included) and simulated time (s)
};

template <class Probe>
outcome run_fixed(diffusion_cloud& cl, Probe& probe, double k, double t_end) {
  const double dt = k * static_cast<double>(probe.limit);
  const std::size_t steps = std::max<std::size_t>(50, static_cast<std::size_t>(std::ceil(t_end / dt)));
  check chk;
  chk.total0 = cl.total(0);
  outcome o;
  const paintsph_bench::stopwatch clock;
  for (std::size_t st = 0; st < steps; ++st) {
    probe.step(cl, static_cast<real>(dt));
    ++o.steps;
    if (!chk(cl)) break;
  }
  o.wall_ms = clock.wall_ms();
  o.simulated = static_cast<double>(o.steps) * dt;
  o.subcycles = o.steps;
  o.stable = chk.reason == "-";
  o.reason = chk.reason;
  o.c_min = chk.c_min;
  o.c_max = chk.c_max;
  o.drift = chk.drift;
  return o;
}

template <class Policy>
outcome run_adaptive(diffusion_cloud& cl, Policy& pol, double t_end, double& k_out, double& limit_out) {
  check chk;
  chk.total0 = cl.total(0);
  outcome o;
  const std::size_t steps = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(t_end / dt_flow)));
  const paintsph_bench::stopwatch clock;
  for (std::size_t st = 0; st < std::min<std::size_t>(steps, 400); ++st) {
    auto ctx = cl.context(static_cast<real>(dt_flow));
    pol.apply(ctx);
    ++o.steps;
    limit_out = static_cast<double>(pol.last_limit());
    k_out = dt_flow / static_cast<double>(pol.last_subcycles()) / limit_out;
    if (!chk(cl)) break;
  }
  o.wall_ms = clock.wall_ms();
  o.simulated = static_cast<double>(o.steps) * dt_flow;
  o.subcycles = pol.total_subcycles();
  o.stable = chk.reason == "-";
  o.reason = chk.reason;
  o.c_min = chk.c_min;
  o.c_max = chk.c_max;
  o.drift = chk.drift;
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::filesystem::path path = "out/diffusion_stability.csv";
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--quick") == 0)
      quick = true;
    else if (std::strcmp(argv[a], "--out") == 0 && a + 1 < argc)
      path = argv[++a];
    else {
      fmt::print(stderr, "usage: diffusion_stability_sweep [--quick] [--out FILE.csv]\n");
      return 2;
    }
  }
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  auto csv = fmt::output_file(path.string());
  const std::string header =
      "sweep,policy,mode,D,dt_limit,binding,limit_h2_over_D,k,dt,stable,reason,steps,subcycles,c_min,c_max,drift,N,threads,"
      "ms_per_simulated_second,ms_per_substep";
  csv.print("{}\n", header);
  fmt::print("{}\n", header);
  const int threads = tbb::info::default_concurrency();
  std::vector<double> ks{0.25, 0.5, 1, 1.5, 2, 3, 4, 8};
  std::vector<double> ds{1e-6, 1e-5, 1e-4, 1e-3, 1e-2};
  if (quick) ks = {0.5, 1, 1.5, 2, 3, 4, 8};
  const double h = 2 * static_cast<double>(s);

  auto emit = [&](const char* pol, const char* mode, double d, double limit, const char* binding, double k, const outcome& o,
                  std::size_t n) {
    const std::string row = fmt::format(
        "diffusion,{},{},{:.3e},{:.4e},{},{:.4f},{:.4f},{:.4e},{},{},{},{},{:.3e},{:.6f},{:.3e},{},{},{:.4f},{:.4f}", pol, mode, d, limit,
        binding, limit * d / (h * h), k, k * limit, o.stable ? 1 : 0, o.reason, o.steps, o.subcycles, o.c_min, o.c_max, o.drift, n, threads,
        o.wall_ms / std::max(o.simulated, 1e-12), o.wall_ms / static_cast<double>(std::max<std::size_t>(o.steps, 1)));
    csv.print("{}\n", row);
    fmt::print("{}\n", row);
    std::fflush(stdout);
  };

  for (int method = 0; method < 2; ++method) {
    const bool curv = method == 1;
    const char* pname = curv ? "curvature_fick" : "fick";
    for (const double d : ds) {
      const double t_end = h * h / d;
      const char* binding = "";
      {  // the real policy at the flow step
        auto cl = make_cloud(d, curv);
        double k = 0, lim = 0;
        outcome o;
        if (curv) {
          ps::diffusion::curvature_fick p;
          p.settings.max_diffusivity = static_cast<real>(d);
          o = run_adaptive(*cl, p, t_end, k, lim);
          curvature_probe probe(*cl);
          binding = probe.binding;
        } else {
          ps::diffusion::fick p;
          o = run_adaptive(*cl, p, t_end, k, lim);
          fick_probe probe(*cl);
          binding = probe.binding;
        }
        emit(pname, "adaptive", d, lim, binding, k, o, cl->fluid.size());
      }
      for (const double k : ks) {
        auto cl = make_cloud(d, curv);
        outcome o;
        double lim = 0;
        if (curv) {
          curvature_probe probe(*cl);
          lim = static_cast<double>(probe.limit);
          o = run_fixed(*cl, probe, k, t_end);
        } else {
          fick_probe probe(*cl);
          lim = static_cast<double>(probe.limit);
          o = run_fixed(*cl, probe, k, t_end);
        }
        emit(pname, "fixed", d, lim, binding, k, o, cl->fluid.size());
      }
    }
  }
  fmt::print(stderr, "wrote {}\n", path.string());
  return 0;
}
