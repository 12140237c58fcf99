// resolution_sweep: the known-answer errors against particle spacing, and their observed order of convergence.
//
//   hydrostatic: scenes::hydrostatic_column (PCISPH, default eta = 1%), settled 3 s (quick 2 s), max_dt = 1 ms;
//                error = RMS pressure error / rho0 g H (bench/common/pressure_cases.hpp).
//   dam_break:   scenes::dam_break (PCISPH, default settings) through the Martin & Moyce table; error = mean
//                (front_mean) and max (front_max) |Z - Z_MM| / Z_MM. Martin & Moyce is an experiment, so this
//                error does not go to zero: it converges to the model's own deviation (no gate, no wall friction).
//   diffusion:   diffusion_sweep's Gaussian (bench/common/gaussian_diffusion.hpp), diffusion::fick on a lattice and
//                on jittered particles (+-0.25 s); error = |sigma^2 / (sigma0^2 + 2 D t) - 1| (variance) and the
//                relative L2 error of c (l2) against the exact Gaussian.
// Spacings: hydrostatic and dam break 0.02, 0.0125, 0.01, 0.00714 m (full: also 0.005 m), i.e. 250 to 5.5k fluid
// particles (full: 16k); each divides the column and tank sizes (a/s = 5, 8, 10, 14, 20): at s = 0.0141 m (a/s = 7.09)
// a dam-break particle left the domain. Diffusion 0.03, 0.02, 0.015, 0.01 m (full: also 0.0075 m). Threads: TBB's
// default; precision: the build's.
//
//   resolution_sweep [--quick] [--out FILE.csv]
// CSV (columns of bench/common/pressure_cases.hpp, case_header; parameter = spacing in m; for diffusion the cost
// columns are per simulated second of diffusion and per flow step, the solver columns 0); the observed orders
// (least-squares slope of log error against log spacing) go to stderr, and as rows with case = order (error =
// the slope, parameter = the coarsest and spacing = the finest spacing of the fit, error_kind = <case>_<kind>).
#include <exception>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "../common/gaussian_diffusion.hpp"
#include "../common/pressure_cases.hpp"
#include "paintsph/diffusion/fick.hpp"

namespace pb = paintsph_bench;
namespace ps = paintsph;

int main(int argc, char** argv) {
  try {
    const auto o = pb::sweep_options::parse(argc, argv, "resolution_sweep");
    std::vector<double> spacings = {0.02, 0.0125, 0.01, 1.0 / 140};
    std::vector<double> diffusion_spacings = {0.03, 0.02, 0.015, 0.01};
    if (!o.quick) {
      spacings.push_back(0.005);
      diffusion_spacings.push_back(0.0075);
    }
    const double settle = o.quick ? 2.0 : 3.0;
    pb::csv_sink csv(o.out, pb::case_header);
    const pb::stopwatch total;
    std::map<std::string, std::pair<std::vector<double>, std::vector<double>>> series;  // key -> (spacings, errors)
    const auto record = [&](const std::string& c, const std::string& method, double sp, const pb::case_result& r, double err,
                            const std::string& kind) {
      csv.row(r.row(c, method, sp, sp, err, kind));
      auto& s = series[c + "," + method + "," + kind];
      s.first.push_back(sp);
      s.second.push_back(err);
      fmt::print(stderr, "[{:6.0f} s] {} {} {} spacing {}: N {}, {} sub-steps, CPU {:.0f} ms, error {:.5f} {}\n", total.wall_ms() / 1e3, c,
                 method, kind, sp, r.n, r.substeps, r.cpu_ms, err, r.flags);
    };

    for (const double sp : spacings) {
      const auto r = pb::run_hydrostatic<pb::pcisph_policies>(sp, settle, pb::pcisph_settings(0.01));
      record("hydrostatic", "pcisph", sp, r, r.error, "pressure_rms");
    }
    for (const double sp : spacings) {
      const auto r = pb::run_dam_break<pb::pcisph_policies>(sp, pb::pcisph_settings(0.01));
      record("dam_break", "pcisph", sp, r, r.error, "front_mean");
      record("dam_break", "pcisph", sp, r, r.error2, "front_max");
    }
    for (const double sp : diffusion_spacings)
      for (const ps::real jitter : {ps::real(0), ps::real(0.25)}) {
        auto cl = pb::gaussian::make_cloud(sp, jitter);
        ps::diffusion::fick f;
        const pb::stopwatch clock;
        const auto run = pb::gaussian::run(f, *cl);
        pb::case_result r;
        r.wall_ms = clock.wall_ms();
        r.cpu_ms = clock.cpu_ms();
        r.n = cl->fluid.size();
        r.substeps = static_cast<std::size_t>(pb::gaussian::steps);
        r.simulated = pb::gaussian::t_end;
        (void)run;
        const std::string method = jitter > 0 ? "fick_jittered" : "fick_lattice";
        record("diffusion", method, sp, r, std::abs(pb::gaussian::mass_weighted_variance(*cl) / pb::gaussian::exact_variance - 1),
               "variance");
        record("diffusion", method, sp, r, pb::gaussian::l2_error(*cl, pb::gaussian::exact), "l2");
      }

    fmt::print(stderr, "observed order of convergence (slope of log error against log spacing):\n");
    for (const auto& [key, s] : series) {
      const double order = pb::convergence_order(s.first, s.second);
      fmt::print(stderr, "  {}: {:.2f} over spacings {} .. {}\n", key, order, s.first.front(), s.first.back());
      const auto comma = key.find(',');
      const auto comma2 = key.find(',', comma + 1);
      csv.row(fmt::format("order,{},{},{},0,{},{},0,0,0,0,0,0,0,0,0,{:.4f},{},", key.substr(comma + 1, comma2 - comma - 1), s.first.front(),
                          s.first.back(), tbb::info::default_concurrency(), pb::precision_name(), order,
                          key.substr(0, comma) + "_" + key.substr(comma2 + 1)));
    }
    return 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "resolution_sweep: {}\n", e.what());
    return 1;
  }
}
