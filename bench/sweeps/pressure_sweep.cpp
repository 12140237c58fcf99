// pressure_sweep: accuracy against cost of the pressure solvers on the two validated scenes.
//
// PCISPH at eta in {10%, 3%, 1%, 0.3%, 0.1%} (mean compression tolerance, default min 3 / max 100 iterations;
// method pcisph_min1: min 1 iteration, eta in {10%, 3%, 1%, 0.3%})
// and DFSPH (divergence-free SPH, pressure::dfsph) at eta in {3%, 1%, 0.3%, 0.1%} (mean compression tolerance eta,
// max compression 10 eta, divergence tolerance eta; pressure_cases.hpp dfsph_settings),
// against WCSPH (Tait, gamma = 7) at speeds of sound c in {10, 20, 40, 80} m/s (quick: 10, 20, 40), on
//   hydrostatic: scenes::hydrostatic_column settled for 3 s (quick 2 s), max_dt = 1 ms; error = RMS of
//                p - rho0 g (H - y) over rho0 g H; density errors = mean and max compression once settled;
//   dam_break:   scenes::dam_break to T = 5.685 (0.406 s), adaptive dt; error = mean (front_mean) and max
//                (front_max) |Z - Z_MM| / Z_MM over the Martin & Moyce table; density errors = the largest
//                compression of any particle and the largest per-sub-step mean compression over the run.
// Spacing 0.01 m (2,000 fluid particles in each scene; quick: 0.0125 m, about 1,000). Threads: TBB's default.
// The precision is the build's (build with -DPAINTSPH_DOUBLE=ON for the double rows).
//
//   pressure_sweep [--quick] [--out FILE.csv]      (CSV on stdout without --out; progress on stderr)
// Columns: bench/common/pressure_cases.hpp (case_header). Cost columns: wall and process-CPU (std::clock) ms
// per simulated second and per sub-step; on a shared machine the CPU columns are the program's own cost.
#include <exception>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "../common/pressure_cases.hpp"

namespace pb = paintsph_bench;

int main(int argc, char** argv) {
  try {
    const auto o = pb::sweep_options::parse(argc, argv, "pressure_sweep");
    const std::vector<double> etas = {0.1, 0.03, 0.01, 0.003, 0.001};
    const std::vector<double> speeds = o.quick ? std::vector<double>{10, 20, 40} : std::vector<double>{10, 20, 40, 80};
    const double spacing = o.quick ? 0.0125 : 0.01;
    const double settle = o.quick ? 2.0 : 3.0;
    pb::csv_sink csv(o.out, pb::case_header);
    const pb::stopwatch total;

    const auto emit = [&](const char* what, const std::string& method, double param, const pb::case_result& r) {
      const std::string c = what;
      if (c == "hydrostatic") {
        csv.row(r.row(c, method, param, spacing, r.error, "pressure_rms"));
      } else {
        csv.row(r.row(c, method, param, spacing, r.error, "front_mean"));
        csv.row(r.row(c, method, param, spacing, r.error2, "front_max"));
      }
      fmt::print(stderr,
                 "[{:6.0f} s] {} {} {}: N {}, {} sub-steps, {:.2f} it/sub-step, CPU {:.0f} ms/simulated s, error {:.4f} "
                 "(max rho error {:.4f}, mean {:.5f}) {}\n",
                 total.wall_ms() / 1e3, c, method, param, r.n, r.substeps,
                 static_cast<double>(r.iterations) / static_cast<double>(std::max<std::size_t>(r.substeps, 1)),
                 r.cpu_ms / std::max(r.simulated, 1e-9), r.error, r.max_density_error, r.mean_density_error, r.flags);
    };

    // pcisph: the default min_iterations = 3; pcisph_min1: min_iterations = 1, so that eta alone decides when to
    // stop (at eta >= 1% the minimum, not eta, is what stops the default solver on these scenes).
    const auto min1 = [](double eta) {
      auto s = pb::pcisph_settings(eta);
      s.min_iterations = 1;
      return s;
    };
    const std::vector<double> etas_min1 = {0.1, 0.03, 0.01, 0.003};
    for (const double eta : etas)
      emit("hydrostatic", "pcisph", eta, pb::run_hydrostatic<pb::pcisph_policies>(spacing, settle, pb::pcisph_settings(eta)));
    for (const double eta : etas_min1)
      emit("hydrostatic", "pcisph_min1", eta, pb::run_hydrostatic<pb::pcisph_policies>(spacing, settle, min1(eta)));
    const std::vector<double> etas_dfsph = {0.03, 0.01, 0.003, 0.001};
    for (const double eta : etas_dfsph)
      emit("hydrostatic", "dfsph", eta, pb::run_hydrostatic<pb::dfsph_policies>(spacing, settle, pb::dfsph_settings(eta)));
    for (const double c : speeds)
      emit("hydrostatic", "wcsph", c, pb::run_hydrostatic<pb::wcsph_policies>(spacing, settle, pb::wcsph_settings(c)));
    for (const double eta : etas)
      emit("dam_break", "pcisph", eta, pb::run_dam_break<pb::pcisph_policies>(spacing, pb::pcisph_settings(eta)));
    for (const double eta : etas_min1) emit("dam_break", "pcisph_min1", eta, pb::run_dam_break<pb::pcisph_policies>(spacing, min1(eta)));
    for (const double eta : etas_dfsph)
      emit("dam_break", "dfsph", eta, pb::run_dam_break<pb::dfsph_policies>(spacing, pb::dfsph_settings(eta)));
    for (const double c : speeds) emit("dam_break", "wcsph", c, pb::run_dam_break<pb::wcsph_policies>(spacing, pb::wcsph_settings(c)));
    return 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "pressure_sweep: {}\n", e.what());
    return 1;
  }
}
