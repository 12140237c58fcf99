// dam_break_sweep: scenes::dam_break (PCISPH, the library's defaults) against Martin & Moyce at several particle
// spacings, for issue 15 item 3 (a dam break whose front deviation does not grow as the spacing shrinks).
//
// Per spacing: particles, sub-steps, mean PCISPH iterations per sub-step, CPU and wall seconds, and per Martin &
// Moyce row the front deviation (Z_sim - Z_MM) / Z_MM of three front measures:
//   max:    the scene's front (largest x of any fluid particle + s/2, dam_break::front), the one the test checks;
//   slab:   the largest x_i whose slab (x_i - s, x_i] holds at least one row of particles across the depth
//           (depth / s of them), + s/2: ignores isolated spray ahead of the body of the front;
//   bottom: the 99.5th percentile of x over the particles of the bottom layers (y < 2 s), + s/2.
// The mean and max |deviation| of each are reported over the rows with T <= 3 and over all nine rows. The
// variants (one thing changed at a time) are flags; the scene is the one a user runs unless a flag says otherwise.
//
//   dam_break_sweep [--quick | --full] [--out FILE.csv] [--spacings 0.01,0.005,0.003333]
//                   [--depth m] [--viscosity nu] [--viscosity-scaled] [--wall-friction f]
//                   [--tolerance eta] [--max-tolerance eta] [--cfl c] [--gravity-dt-factor f] [--max-dt s]
//                   [--mirrored] [--early] [--verbose]
//
// --quick: 0.01 and 0.005 m only. Spacings: the default finest is a / 30 = 3.33 mm (0.0033 m does not divide
// a = 0.1 m: the column would be 30 x 60 particles of 3.3 mm, 1% narrower and lower than a x 2a).
// --depth: the tank's z extent (default the scene's 0.1 m); a thinner tank is cheaper, with the same walls.
// --viscosity: the scene viscosity nu (default the scene's); --viscosity-scaled: nu * (s / 0.01 m), i.e. nu at
// 1 cm shrinking linearly with the spacing, like an artificial viscosity alpha h c.
// --wall-friction: viscosity.wall_friction (1 = no-slip, the default; 0 = free slip).
// --tolerance / --max-tolerance: pcisph mean and largest compression tolerances (defaults 0.01 and 0.01).
// --mirrored: pcisph's earlier wall model (p_b = p_i) instead of the extrapolated wall pressure.
// --early: also print the first 40 ms in 2 ms frames (column top, centre of mass, largest compression).
// Progress and per-row tables go to stderr; the CSV (one row per spacing, per front measure) to --out or stdout.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <exception>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <tbb/info.h>

#include "../common/sweep_common.hpp"
#include "paintsph/paintsph.hpp"
#include "scenes/scenes.hpp"

namespace pb = paintsph_bench;
namespace ps = paintsph;
using ps::real;

namespace {

struct options {
  std::vector<double> spacings{0.01, 0.005, 0.1 / 30};
  double depth = -1;      // < 0: the scene's
  double viscosity = -1;  // < 0: the scene's
  bool viscosity_scaled = false;
  double wall_friction = -1;  // < 0: the default
  double cfl = -1, max_dt = -1;
  ps::pressure::pcisph::settings_type pcisph;
  bool early = false, verbose = false;
  std::string out;
};

std::vector<double> parse_list(std::string_view flag, std::string_view list) {
  std::vector<double> out;
  std::size_t pos = 0;
  while (pos <= list.size()) {
    const std::size_t comma = std::min(list.find(',', pos), list.size());
    const std::string item(list.substr(pos, comma - pos));
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (item.empty() || used != item.size() || !(v > 0) || v > 1)
      throw std::invalid_argument(fmt::format("{} {}: each spacing must be a number in (0, 1] m", flag, list));
    out.push_back(v);
    pos = comma + 1;
  }
  return out;
}

options parse(int argc, char** argv) {
  options o;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(fmt::format("{} needs a value", a));
      return argv[++i];
    };
    auto number = [&]() { return std::stod(value()); };
    if (a == "--quick") {
      o.spacings = {0.01, 0.005};
    } else if (a == "--full") {
    } else if (a == "--out") {
      o.out = value();
    } else if (a == "--spacings") {
      o.spacings = parse_list(a, value());
    } else if (a == "--depth") {
      o.depth = number();
    } else if (a == "--viscosity") {
      o.viscosity = number();
    } else if (a == "--viscosity-scaled") {
      o.viscosity_scaled = true;
    } else if (a == "--wall-friction") {
      o.wall_friction = number();
    } else if (a == "--tolerance") {
      o.pcisph.tolerance = static_cast<real>(number());
    } else if (a == "--max-tolerance") {
      o.pcisph.max_tolerance = static_cast<real>(number());
    } else if (a == "--gravity-dt-factor") {
      o.pcisph.gravity_dt_factor = static_cast<real>(number());
    } else if (a == "--cfl") {
      o.cfl = number();
    } else if (a == "--max-dt") {
      o.max_dt = number();
    } else if (a == "--mirrored") {
      o.pcisph.wall = ps::pressure::wall_model::mirrored;
    } else if (a == "--early") {
      o.early = true;
    } else if (a == "--verbose") {
      o.verbose = true;
    } else {
      throw std::invalid_argument(fmt::format(
          "unknown flag {} (usage: dam_break_sweep [--quick | --full] [--out FILE.csv] [--spacings a,b,c] [--depth m] [--viscosity nu] "
          "[--viscosity-scaled] [--wall-friction f] [--tolerance eta] [--max-tolerance eta] [--gravity-dt-factor f] [--cfl c] "
          "[--max-dt s] [--mirrored] [--early] [--verbose])",
          a));
    }
  }
  return o;
}

/// The three front measures of one state, m.
struct fronts {
  double max = 0, slab = 0, bottom = 0;
};

fronts measure_fronts(const ps::scenes::dam_break& scene, const ps::particle_set& p) {
  const double s = static_cast<double>(scene.spacing);
  fronts f;
  f.max = static_cast<double>(scene.front(p));
  std::vector<double> x, bottom;
  x.reserve(p.size());
  for (const auto& q : p.positions()) {
    x.push_back(static_cast<double>(q.x()));
    if (static_cast<double>(q.y()) < 2 * s) bottom.push_back(static_cast<double>(q.x()));
  }
  std::sort(x.begin(), x.end());
  // Slab: walk down from the largest x until the slab (x_i - s, x_i] holds k particles.
  const auto k = static_cast<std::size_t>(std::max(1.0, std::floor(static_cast<double>(scene.depth) / s + 0.5)));
  f.slab = x.empty() ? 0 : x.front() + s / 2;
  std::size_t lo = x.size();  // first index with x > x_i - s
  for (std::size_t i = x.size(); i-- > 0;) {
    while (lo > 0 && x[lo - 1] > x[i] - s) --lo;
    if (lo > i) lo = i;
    if (i - lo + 1 >= k) {
      f.slab = x[i] + s / 2;
      break;
    }
  }
  if (!bottom.empty()) {
    std::sort(bottom.begin(), bottom.end());
    const auto idx = static_cast<std::size_t>(std::floor(0.995 * static_cast<double>(bottom.size() - 1)));
    f.bottom = bottom[idx] + s / 2;
  }
  return f;
}

/// The time lead of a simulated front Z (in units of a) at dimensionless time T over Martin & Moyce: T_MM(Z) - T,
/// with T_MM the table's piecewise-linear inverse (extrapolated from its first and last segments).
double time_lead(double T, double Z) {
  const auto& mm = ps::scenes::martin_moyce;
  std::size_t k = 0;
  while (k + 2 < mm.size() && Z > mm[k + 1][1]) ++k;
  const double t0 = mm[k][0], z0 = mm[k][1], t1 = mm[k + 1][0], z1 = mm[k + 1][1];
  return t0 + (Z - z0) * (t1 - t0) / (z1 - z0) - T;
}

struct stats {
  double sum_early = 0, max_early = 0, sum_all = 0, max_all = 0;
  std::size_t n_early = 0, n_all = 0;
  void add(double T, double dev) {
    const double d = std::abs(dev);
    sum_all += d;
    max_all = std::max(max_all, d);
    ++n_all;
    if (T <= 3) {
      sum_early += d;
      max_early = std::max(max_early, d);
      ++n_early;
    }
  }
  [[nodiscard]] double mean_early() const { return n_early ? sum_early / static_cast<double>(n_early) : 0; }
  [[nodiscard]] double mean_all() const { return n_all ? sum_all / static_cast<double>(n_all) : 0; }
};

}  // namespace

int main(int argc, char** argv) try {
  const options o = parse(argc, argv);
  std::string row_header;
  for (const auto& [T, Z] : ps::scenes::martin_moyce) row_header += fmt::format(",dev_T{:.3f}", T);
  pb::csv_sink csv(o.out,
                   "spacing,depth,viscosity,wall_friction,tolerance,max_tolerance,particles,threads,precision,substeps,"
                   "mean_iterations,max_iterations,max_compression,cpu_s,wall_s,flags,front,mean_T3,max_T3,mean_all,max_all" +
                       row_header);
  const pb::stopwatch total;
  for (const double sp : o.spacings) {
    ps::scenes::dam_break scene;
    scene.spacing = static_cast<real>(sp);
    if (o.depth > 0) scene.depth = static_cast<real>(o.depth);
    if (o.viscosity >= 0) scene.viscosity = static_cast<real>(o.viscosity);
    if (o.viscosity_scaled) scene.viscosity = static_cast<real>(static_cast<double>(scene.viscosity) * sp / 0.01);
    ps::simulation_builder<> b;
    scene.configure(b);
    b.pressure(o.pcisph);
    if (o.wall_friction >= 0) {
      ps::viscosity::explicit_laplacian::settings_type v;
      v.wall_friction = static_cast<real>(o.wall_friction);
      b.viscosity(v);
    }
    if (o.cfl > 0 || o.max_dt > 0) {
      ps::simulation_settings s;
      s.spacing = static_cast<real>(sp);
      if (o.cfl > 0) s.cfl = static_cast<real>(o.cfl);
      if (o.max_dt > 0) s.max_dt = static_cast<real>(o.max_dt);
      b.settings(s);
    }
    auto sim = b.build();
    const std::size_t n = sim.particles().size();
    fmt::print(stderr, "[{:6.0f} s] spacing {:.5f} m: {} fluid, {} wall particles, depth {} m, nu {:.3g} m^2/s\n", total.wall_ms() / 1e3,
               sp, n, sim.boundary().size(), static_cast<double>(scene.depth), static_cast<double>(scene.viscosity));
    std::size_t substeps = 0, iterations = 0, max_iterations = 0;
    double max_compression = 0;
    std::string flags;
    const auto account = [&](const ps::step_report& r) {
      substeps += r.substeps;
      iterations += r.pressure_iterations;
      max_iterations = std::max(max_iterations, r.max_pressure_iterations);
      max_compression = std::max(max_compression, static_cast<double>(r.max_density_error));
      const auto flag = [&](bool on, const char* name) {
        if (!on || flags.find(name) != std::string::npos) return;
        if (!flags.empty()) flags += '+';
        flags += name;
      };
      flag(r.pressure_not_converged, "pressure_not_converged");
      flag(r.non_finite_state, "non_finite_state");
      flag(r.particles_left_domain, "particles_left_domain");
      flag(r.dt_at_minimum, "dt_at_minimum");
      flag(r.frame_incomplete, "frame_incomplete");
    };
    const pb::stopwatch clock;
    if (o.early) {
      fmt::print(stderr, "   t ms   top/2a  ycom/a  front/a  max compr  it/step\n");
      for (int f = 1; f <= 20; ++f) {
        const auto r = sim.advance(0.002);
        account(r);
        double top = 0, ycom = 0;
        for (const auto& q : sim.particles().positions()) {
          top = std::max(top, static_cast<double>(q.y()));
          ycom += static_cast<double>(q.y());
        }
        ycom /= static_cast<double>(n);
        const double a = static_cast<double>(scene.a);
        fmt::print(stderr, "  {:5.1f}  {:6.4f}  {:6.4f}  {:6.4f}  {:8.4f}  {:6.2f}\n", 1e3 * sim.time(), (top + sp / 2) / (2 * a), ycom / a,
                   static_cast<double>(scene.front(sim.particles())) / a, static_cast<double>(r.max_density_error),
                   static_cast<double>(r.pressure_iterations) / static_cast<double>(std::max<std::size_t>(r.substeps, 1)));
      }
    }
    stats st_max, st_slab, st_bottom;
    std::vector<double> dev_max, dev_slab, dev_bottom;
    if (o.verbose) fmt::print(stderr, "     T   Z(MM)   max      slab     bottom   (deviation)  lead in T\n");
    scene.compare_martin_moyce(sim, [&](double T, double Z, double dev, const ps::step_report& r) {
      account(r);
      const fronts f = measure_fronts(scene, sim.particles());
      const double a = static_cast<double>(scene.a);
      const double ds = (f.slab / a - Z) / Z, db = (f.bottom / a - Z) / Z;
      st_max.add(T, dev);
      st_slab.add(T, ds);
      st_bottom.add(T, db);
      dev_max.push_back(dev);
      dev_slab.push_back(ds);
      dev_bottom.push_back(db);
      if (o.verbose)
        fmt::print(stderr, "  {:5.3f}  {:5.3f}  {:+6.1f}%  {:+6.1f}%  {:+6.1f}%   {:+6.3f}  it/step {:.2f}, max compression {:.4f}{}\n", T,
                   Z, 100 * dev, 100 * ds, 100 * db, time_lead(T, Z * (1 + dev)),
                   static_cast<double>(r.pressure_iterations) / static_cast<double>(std::max<std::size_t>(r.substeps, 1)),
                   static_cast<double>(r.max_density_error), r.any_flag() ? " FLAGGED" : "");
    });
    const double cpu_s = clock.cpu_ms() / 1e3, wall_s = clock.wall_ms() / 1e3;
    const double mean_it = static_cast<double>(iterations) / static_cast<double>(std::max<std::size_t>(substeps, 1));
    const auto& set = sim.pressure_policy().settings;
    const double friction = o.wall_friction >= 0 ? o.wall_friction : 1.0;
    const auto emit = [&](const char* name, const stats& st, const std::vector<double>& devs) {
      std::string cols;
      for (const double d : devs) cols += fmt::format(",{:.5f}", d);
      csv.row(fmt::format("{:.6f},{},{:.3g},{},{},{},{},{},{},{},{:.3f},{},{:.5f},{:.2f},{:.2f},{},{},{:.5f},{:.5f},{:.5f},{:.5f}{}", sp,
                          static_cast<double>(scene.depth), static_cast<double>(scene.viscosity), friction,
                          static_cast<double>(set.tolerance), static_cast<double>(set.max_tolerance), n, tbb::info::default_concurrency(),
                          pb::precision_name(), substeps, mean_it, max_iterations, max_compression, cpu_s, wall_s, flags, name,
                          st.mean_early(), st.max_early, st.mean_all(), st.max_all, cols));
    };
    emit("max", st_max, dev_max);
    emit("slab", st_slab, dev_slab);
    emit("bottom", st_bottom, dev_bottom);
    fmt::print(stderr,
               "[{:6.0f} s] spacing {:.5f} m: {} sub-steps, {:.2f} iterations/sub-step (max {}), CPU {:.1f} s, wall {:.1f} s{}\n"
               "           T <= 3 mean/max |dev|: max {:.1f}/{:.1f}%, slab {:.1f}/{:.1f}%, bottom {:.1f}/{:.1f}%; all rows: max "
               "{:.1f}/{:.1f}%\n",
               total.wall_ms() / 1e3, sp, substeps, mean_it, max_iterations, cpu_s, wall_s, flags.empty() ? "" : " flags " + flags,
               100 * st_max.mean_early(), 100 * st_max.max_early, 100 * st_slab.mean_early(), 100 * st_slab.max_early,
               100 * st_bottom.mean_early(), 100 * st_bottom.max_early, 100 * st_max.mean_all(), 100 * st_max.max_all);
  }
  return 0;
} catch (const std::exception& e) {
  fmt::print(stderr, "dam_break_sweep: {}\n", e.what());
  return 2;
}
