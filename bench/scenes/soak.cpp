// soak: long runs of the shipped scenes and a large dam break (issue 19, item 4). Not part of the test run; see
// scripts/soak.sh and docs/validation.md, "Soak and stress".
//
//   soak [--scene NAME|all|none] [--substeps N] [--threads T] [--report-every K] [--budget-seconds S]
//        [--dam-break-particles N] [--dam-break-substeps M] [--warmup F] [--rss-tolerance R] [--drift-limit D] [--list]
//     --scene                a scene of bench/common/scene_catalog.hpp (as scene_runner --list), all (default
//                            unless --dam-break-particles is given) or none
//     --substeps             sub-steps per scene (default 100000); the run stops at the first frame end at or past it
//     --threads              oneTBB threads (default 1)
//     --report-every         a progress row every K sub-steps (default: a tenth of --substeps)
//     --budget-seconds       stop a scene once it has used this much CPU time (default 0: no limit); the run is then
//                            reported as cut short, with the sub-steps it did
//     --dam-break-particles  also run scenes::dam_break with about N fluid particles (PCISPH, the library's defaults)
//     --dam-break-substeps   its sub-steps (default 50), in frames of 1 ms
//     --warmup               fraction of the sub-steps after which the memory baseline is taken (default 0.1)
//     --rss-tolerance        allowed RSS growth after the warm-up, relative (default 0.05)
//     --drift-limit          allowed relative conservation drift (default 1e-6)
//
// Each scene is stepped frame by frame (sim.advance(1/60 s) with the scene's own per-frame work, exactly as
// scene_runner does) until N sub-steps are done. After every frame it measures, in double: the kinetic and
// potential energy of the fluid; the liquid volume (fluid m / rho0 + the paper's wetness and residue) and the
// pigment (fluid m c_k + the paper map's deposits, and separately fluid + boundary_set::deposited) against what the
// scene put in and took out itself (scene_ledger); the current RSS (/proc/self/statm) and the peak RSS
// (getrusage ru_maxrss). Drift = |now + removed - added| / added, the largest over all frames and pigments.
//
// A scene fails (exit status 1, the reason printed) when a frame raised a fault flag (step_report::any_flag():
// pressure_not_converged, non_finite_state, particles_left_domain, dt_at_minimum, frame_incomplete,
// invalid_frame_dt; frame_carried is counted but is not a fault), when a drift reached --drift-limit, or when the
// largest RSS after the warm-up exceeds the RSS read at the end of the warm-up by more than --rss-tolerance while
// the fluid particle count did not grow as much (a scene that keeps emitting, as pollock does, grows legitimately: its memory per added
// particle is printed instead). The peak RSS and the RSS are the whole process's, so run one scene per process for clean memory figures
// (scripts/soak.sh does).
#include <sys/resource.h>
#include <unistd.h>

#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <ctime>
#include <exception>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "../common/dam_break_case.hpp"
#include "../common/scene_catalog.hpp"

namespace ps = paintsph;

namespace {

struct options {
  std::string scene;  // empty: all, unless the dam break is asked for
  std::size_t substeps = 100000;
  std::size_t threads = 1;
  std::size_t report_every = 0;  // 0: substeps / 10
  double budget_seconds = 0;
  std::size_t dam_break_particles = 0;
  std::size_t dam_break_substeps = 50;
  double warmup = 0.1;
  double rss_tolerance = 0.05;
  double drift_limit = 1e-6;
};

// --- memory -----------------------------------------------------------------------------------------------
double sampled_peak_mb = 0;  // the largest rss_mb() reading so far
double rss_mb() {            // resident set now, MB (/proc/self/statm, second field, pages)
  std::ifstream in("/proc/self/statm");
  double size = 0, resident = 0;
  in >> size >> resident;
  const double mb = resident * static_cast<double>(sysconf(_SC_PAGESIZE)) / 1e6;
  sampled_peak_mb = std::max(sampled_peak_mb, mb);
  return mb;
}
// Peak resident set of the process so far, MB: getrusage's ru_maxrss (kB on Linux), or the largest statm reading
// taken, when larger (the kernel syncs its per-thread RSS counters lazily, so ru_maxrss can trail statm by some
// pages).
double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return std::max(static_cast<double>(u.ru_maxrss) * 1024.0 / 1e6, sampled_peak_mb);
}
double cpu_s() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

// --- flags ------------------------------------------------------------------------------------------------
struct flag_count {
  std::string_view name;
  bool fault = true;         // counts as a failure
  std::size_t frames = 0;    // frames that raised it
  std::size_t substeps = 0;  // sub-steps of those frames
};

std::array<flag_count, 7> fresh_flags() {
  return {{{"pressure_not_converged"},
           {"non_finite_state"},
           {"particles_left_domain"},
           {"dt_at_minimum"},
           {"frame_incomplete"},
           {"invalid_frame_dt"},
           {"frame_carried", false}}};
}

void count_flags(const ps::step_report& r, std::array<flag_count, 7>& f) {
  const bool on[7] = {r.pressure_not_converged, r.non_finite_state, r.particles_left_domain, r.dt_at_minimum,
                      r.frame_incomplete,       r.invalid_frame_dt, r.frame_carried};
  for (std::size_t k = 0; k < f.size(); ++k)
    if (on[k]) {
      ++f[k].frames;
      f[k].substeps += r.substeps;
    }
}

std::string flag_names(const std::array<flag_count, 7>& f) {  // "name (frames / sub-steps), ..." or "none"
  std::string out;
  for (const flag_count& c : f)
    if (c.frames > 0) out += fmt::format("{}{} ({} frames / {} sub-steps)", out.empty() ? "" : ", ", c.name, c.frames, c.substeps);
  return out.empty() ? "none" : out;
}

// --- conservation -----------------------------------------------------------------------------------------
struct drift {
  double liquid = 0;    // signed (now + removed - added) / added
  double pigment = 0;   // signed, the pigment component with the largest |drift| (fluid + paper map)
  double boundary = 0;  // the same with boundary_set::deposited in place of the map
  bool has_pigment = false;
};

drift drift_of(const paintsph_bench::scene_measure& m, const paintsph_bench::scene_ledger& l) {
  drift d;
  const double v = l.added.liquid_volume;
  if (v > 0) d.liquid = (m.totals.liquid_volume + l.removed.liquid_volume - v) / v;
  for (std::size_t k = 0; k < l.added.pigment.size(); ++k) {
    const double want = l.added.pigment[k];
    if (!(want > 0)) continue;
    d.has_pigment = true;
    const double removed = k < l.removed.pigment.size() ? l.removed.pigment[k] : 0.0;
    const double a = ((k < m.totals.pigment.size() ? m.totals.pigment[k] : 0.0) + removed - want) / want;
    const double b = ((k < m.pigment_on_boundary.size() ? m.pigment_on_boundary[k] : 0.0) + removed - want) / want;
    if (std::abs(a) > std::abs(d.pigment)) d.pigment = a;
    if (std::abs(b) > std::abs(d.boundary)) d.boundary = b;
  }
  return d;
}

// --- one soak ---------------------------------------------------------------------------------------------
struct soak_result {
  std::string name;
  std::size_t substeps = 0, frames = 0;
  double simulated = 0;
  std::size_t fluid0 = 0, fluid_warm = 0, fluid_end = 0, boundary = 0;
  double energy0 = 0, energy_end = 0, kinetic_end = 0;
  drift worst;  // largest |drift| over all frames (each quantity separately)
  drift end;    // at the end
  double rss_warm = 0, rss_end = 0, rss_max_after_warm = 0, peak = 0;
  double cpu_ms_per_substep = 0, wall_s = 0;
  std::size_t pressure_iterations = 0;                 // summed over sub-steps
  double dt_min = std::numeric_limits<double>::max();  // smallest sub-step, s
  std::array<flag_count, 7> flags = fresh_flags();
  bool cut_short = false;  // stopped at --budget-seconds
  std::vector<std::string> failures;
};

std::string pct(double x) { return fmt::format("{:+.2f}%", 100 * x); }
std::string sci(double x) { return fmt::format("{:+.2e}", x); }

soak_result soak(std::string_view name, paintsph_bench::scene_run& run, std::size_t target, const options& o) {
  soak_result r;
  r.name = std::string(name);
  run.track_conservation();
  const paintsph_bench::scene_measure m0 = run.measure();
  r.fluid0 = m0.fluid;
  r.boundary = m0.boundary;
  r.energy0 = m0.kinetic + m0.potential;
  const std::size_t every = o.report_every > 0 ? o.report_every : std::max<std::size_t>(target / 10, 1);
  const auto warm_at = static_cast<std::size_t>(std::ceil(o.warmup * static_cast<double>(target)));
  bool warm = false;
  const double cpu0 = cpu_s();
  const auto wall0 = std::chrono::steady_clock::now();
  double cpu_mark = cpu0;
  std::size_t sub_mark = 0, next_report = every, iterations_mark = 0;
  double dt_min_since = std::numeric_limits<double>::max();  // smallest sub-step since the last row, s
  fmt::print("{}: {} fluid + {} boundary particles, {} sub-steps, {} thread(s)\n", name, m0.fluid, m0.boundary, target, o.threads);
  fmt::print("  {:>9} {:>9} {:>8} {:>12} {:>10} {:>10} {:>10} {:>9} {:>9} {:>8} {:>6} {:>9}  flags\n", "sub-steps", "sim_s", "fluid",
             "energy_J", "liquid", "pigment", "pig_bnd", "rss_MB", "peak_MB", "cpu_ms", "iters", "dt_min");
  std::fflush(stdout);
  paintsph_bench::scene_measure m = m0;
  while (r.substeps < target) {
    const ps::step_report rep = run.frame(r.frames++);
    r.substeps += rep.substeps;
    r.pressure_iterations += rep.pressure_iterations;
    if (rep.substeps > 0) dt_min_since = std::min(dt_min_since, static_cast<double>(rep.dt_min));
    r.dt_min = std::min(r.dt_min, dt_min_since);
    count_flags(rep, r.flags);
    m = run.measure();
    const drift d = drift_of(m, run.ledger());
    r.worst.liquid = std::abs(d.liquid) > std::abs(r.worst.liquid) ? d.liquid : r.worst.liquid;
    r.worst.pigment = std::abs(d.pigment) > std::abs(r.worst.pigment) ? d.pigment : r.worst.pigment;
    r.worst.boundary = std::abs(d.boundary) > std::abs(r.worst.boundary) ? d.boundary : r.worst.boundary;
    r.worst.has_pigment = d.has_pigment;
    r.end = d;
    const double rss = rss_mb();
    if (!warm && r.substeps >= warm_at) {
      warm = true;
      r.rss_warm = rss;
      r.fluid_warm = m.fluid;
    }
    if (warm) r.rss_max_after_warm = std::max(r.rss_max_after_warm, rss);
    const bool over_budget = o.budget_seconds > 0 && cpu_s() - cpu0 >= o.budget_seconds;
    if (r.substeps >= next_report || r.substeps >= target || over_budget) {
      const double cpu = cpu_s();
      const double n = static_cast<double>(std::max<std::size_t>(r.substeps - sub_mark, 1));
      fmt::print("  {:>9} {:>9.3f} {:>8} {:>12.5e} {:>10} {:>10} {:>10} {:>9.1f} {:>9.1f} {:>8.3f} {:>6.2f} {:>9.2e}  {}\n", r.substeps,
                 run.time(), m.fluid, m.kinetic + m.potential, sci(d.liquid), d.has_pigment ? sci(d.pigment) : "-",
                 d.has_pigment ? sci(d.boundary) : "-", rss, peak_rss_mb(), 1e3 * (cpu - cpu_mark) / n,
                 static_cast<double>(r.pressure_iterations - iterations_mark) / n, dt_min_since, flag_names(r.flags));
      std::fflush(stdout);
      cpu_mark = cpu;
      sub_mark = r.substeps;
      iterations_mark = r.pressure_iterations;
      dt_min_since = std::numeric_limits<double>::max();
      while (next_report <= r.substeps) next_report += every;
    }
    if (over_budget) {
      r.cut_short = r.substeps < target;
      break;
    }
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  r.cpu_ms_per_substep = 1e3 * (cpu_s() - cpu0) / static_cast<double>(std::max<std::size_t>(r.substeps, 1));
  r.simulated = run.time();
  r.fluid_end = m.fluid;
  r.energy_end = m.kinetic + m.potential;
  r.kinetic_end = m.kinetic;
  r.rss_end = rss_mb();
  r.peak = peak_rss_mb();
  if (!warm) {  // fewer frames than the warm-up: the baseline is the end
    r.rss_warm = r.rss_max_after_warm = r.rss_end;
    r.fluid_warm = r.fluid_end;
  }

  // The verdict.
  for (const flag_count& c : r.flags)
    if (c.fault && c.frames > 0) r.failures.push_back(fmt::format("flag {} in {} frames ({} sub-steps)", c.name, c.frames, c.substeps));
  if (std::abs(r.worst.liquid) >= o.drift_limit)
    r.failures.push_back(fmt::format("liquid volume drift {:.3e} >= {:.0e}", r.worst.liquid, o.drift_limit));
  if (std::abs(r.worst.pigment) >= o.drift_limit)
    r.failures.push_back(fmt::format("pigment drift (fluid + paper map) {:.3e} >= {:.0e}", r.worst.pigment, o.drift_limit));
  if (std::abs(r.worst.boundary) >= o.drift_limit)
    r.failures.push_back(fmt::format("pigment drift (fluid + boundary deposits) {:.3e} >= {:.0e}", r.worst.boundary, o.drift_limit));
  const double grew = r.rss_warm > 0 ? (r.rss_max_after_warm - r.rss_warm) / r.rss_warm : 0.0;
  const double particles_grew =
      r.fluid_warm > 0 ? (static_cast<double>(r.fluid_end) - static_cast<double>(r.fluid_warm)) / static_cast<double>(r.fluid_warm) : 0.0;
  if (grew > o.rss_tolerance && particles_grew <= o.rss_tolerance)
    r.failures.push_back(fmt::format("RSS grew {} after the warm-up ({:.1f} -> {:.1f} MB) while the particles went {} -> {}", pct(grew),
                                     r.rss_warm, r.rss_max_after_warm, r.fluid_warm, r.fluid_end));
  if (r.cut_short)
    r.failures.push_back(fmt::format("cut short at --budget-seconds {} after {} of {} sub-steps", o.budget_seconds, r.substeps, target));

  fmt::print("{}: {} sub-steps in {} frames, {:.3f} simulated s, {:.1f} s wall, {:.3f} CPU ms per sub-step\n", name, r.substeps, r.frames,
             r.simulated, r.wall_s, r.cpu_ms_per_substep);
  fmt::print("  pressure iterations per sub-step {:.2f}, sub-steps from {:.3e} s, mean {:.3e} s\n",
             static_cast<double>(r.pressure_iterations) / static_cast<double>(std::max<std::size_t>(r.substeps, 1)), r.dt_min,
             r.simulated / static_cast<double>(std::max<std::size_t>(r.substeps, 1)));
  fmt::print("  fluid particles {} -> {} (after warm-up {}), boundary {}\n", r.fluid0, r.fluid_end, r.fluid_warm, r.boundary);
  fmt::print("  energy (kinetic + potential) {:.6e} J -> {:.6e} J (kinetic at the end {:.3e} J)\n", r.energy0, r.energy_end, r.kinetic_end);
  fmt::print("  drift, largest over frames: liquid {}, pigment (map) {}, pigment (boundary) {}; at the end: {}, {}, {}\n",
             sci(r.worst.liquid), r.worst.has_pigment ? sci(r.worst.pigment) : "-", r.worst.has_pigment ? sci(r.worst.boundary) : "-",
             sci(r.end.liquid), r.end.has_pigment ? sci(r.end.pigment) : "-", r.end.has_pigment ? sci(r.end.boundary) : "-");
  fmt::print("  RSS after warm-up {:.1f} MB, largest after it {:.1f} MB ({}), at the end {:.1f} MB, peak {:.1f} MB", r.rss_warm,
             r.rss_max_after_warm, pct(grew), r.rss_end, r.peak);
  if (r.fluid_end > r.fluid_warm)
    fmt::print("; {:.0f} bytes per fluid particle added after the warm-up",
               1e6 * (r.rss_end - r.rss_warm) / static_cast<double>(r.fluid_end - r.fluid_warm));
  fmt::print("\n  flags: {}\n", flag_names(r.flags));
  for (const std::string& f : r.failures) fmt::print("  FAIL: {}\n", f);
  if (r.failures.empty()) fmt::print("  pass\n");
  fmt::print("\n");
  std::fflush(stdout);
  return r;
}

void usage(std::FILE* to) {
  fmt::print(
      to,
      "usage: soak [--scene NAME|all|none] [--substeps N] [--threads T] [--report-every K] [--budget-seconds S]\n"
      "            [--dam-break-particles N] [--dam-break-substeps M] [--warmup F] [--rss-tolerance R] [--drift-limit D] [--list]\n");
}

std::size_t parse_count(const std::string& s) {  // 100000, 100k, 1M, 1e5
  const double v = std::stod(s);
  double mult = 1;
  if (!s.empty() && (s.back() == 'k' || s.back() == 'K')) mult = 1e3;
  if (!s.empty() && (s.back() == 'm' || s.back() == 'M')) mult = 1e6;
  if (!(v * mult >= 0)) throw std::invalid_argument("a count must be >= 0: " + s);
  return static_cast<std::size_t>(std::llround(v * mult));
}

}  // namespace

int main(int argc, char** argv) try {
  options o;
  bool list = false;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(fmt::format("{} needs a value", a));
      return argv[++i];
    };
    if (a == "--scene")
      o.scene = value();
    else if (a == "--substeps")
      o.substeps = parse_count(value());
    else if (a == "--threads")
      o.threads = std::max<std::size_t>(parse_count(value()), 1);
    else if (a == "--report-every")
      o.report_every = parse_count(value());
    else if (a == "--budget-seconds")
      o.budget_seconds = std::stod(value());
    else if (a == "--dam-break-particles")
      o.dam_break_particles = parse_count(value());
    else if (a == "--dam-break-substeps")
      o.dam_break_substeps = parse_count(value());
    else if (a == "--warmup")
      o.warmup = std::stod(value());
    else if (a == "--rss-tolerance")
      o.rss_tolerance = std::stod(value());
    else if (a == "--drift-limit")
      o.drift_limit = std::stod(value());
    else if (a == "--list")
      list = true;
    else if (a == "--help" || a == "-h") {
      usage(stdout);
      return 0;
    } else {
      usage(stderr);
      return 2;
    }
  }
  if (list) {
    for (const auto& e : paintsph_bench::all_scenes()) fmt::print("{:<14} {}\n", e.name, e.about);
    return 0;
  }
  if (o.scene.empty()) o.scene = o.dam_break_particles > 0 ? "none" : "all";
  std::vector<const paintsph_bench::scene_entry*> selected;
  for (const auto& e : paintsph_bench::all_scenes())
    if (o.scene == "all" || o.scene == e.name) selected.push_back(&e);
  if (selected.empty() && o.scene != "none") {
    fmt::print(stderr, "soak: unknown scene '{}' (see --list)\n", o.scene);
    return 2;
  }
  const tbb::global_control gc(tbb::global_control::max_allowed_parallelism, o.threads);
  fmt::print("soak: {} precision, {} thread(s), {} sub-steps per scene, drift limit {:.0e}, RSS tolerance {} after {}% warm-up\n\n",
             ps::is_double_precision ? "double" : "float", o.threads, o.substeps, o.drift_limit, pct(o.rss_tolerance), 100 * o.warmup);
  std::vector<soak_result> results;
  for (const auto* e : selected) {
    const std::unique_ptr<paintsph_bench::scene_run> run = e->make();
    results.push_back(soak(e->name, *run, o.substeps, o));
  }
  if (o.dam_break_particles > 0) {
    using pol = ps::policies<ps::neighbor::uniform_grid, ps::pressure::pcisph>;
    const double rss_before = rss_mb();
    const double cpu0 = cpu_s();
    auto sim =
        paintsph_bench::build_dam_break<pol>(o.dam_break_particles, ps::simulation_settings{}, ps::pressure::pcisph::settings_type{});
    const double build_s = cpu_s() - cpu0;
    auto run = paintsph_bench::make_run(std::move(sim), paintsph_bench::no_hooks{});
    run->frame_length(1e-3);
    const double rss_built = rss_mb();
    const std::string name = fmt::format("dam_break_{}", o.dam_break_particles);
    fmt::print("{}: built in {:.1f} CPU s; RSS {:.1f} MB before, {:.1f} MB after building\n", name, build_s, rss_before, rss_built);
    soak_result r = soak(name, *run, o.dam_break_substeps, o);
    const double n = static_cast<double>(r.fluid0 + r.boundary);
    fmt::print("{}: peak RSS {:.1f} MB = {:.0f} bytes per particle ({} fluid + {} boundary), {:.0f} bytes per fluid particle\n\n", name,
               r.peak, 1e6 * r.peak / n, r.fluid0, r.boundary, 1e6 * r.peak / static_cast<double>(r.fluid0));
    results.push_back(std::move(r));
  }

  fmt::print("summary ({} thread(s)):\n", o.threads);
  fmt::print("| {:<18} | {:>9} | {:>8} | {:>13} | {:>13} | {:>10} | {:>10} | {:>10} | {:>8} | {:>8} | {:>8} | {:>8} | {} |\n", "scene",
             "sub-steps", "sim_s", "energy_0_J", "energy_end_J", "liquid", "pigment", "pig_bnd", "rss_warm", "rss_end", "peak_MB", "cpu_ms",
             "flags");
  int status = 0;
  for (const soak_result& r : results) {
    fmt::print(
        "| {:<18} | {:>9} | {:>8.2f} | {:>13.6e} | {:>13.6e} | {:>10} | {:>10} | {:>10} | {:>8.1f} | {:>8.1f} | {:>8.1f} | {:>8.3f} | {} "
        "|\n",
        r.name, r.substeps, r.simulated, r.energy0, r.energy_end, sci(r.worst.liquid), r.worst.has_pigment ? sci(r.worst.pigment) : "-",
        r.worst.has_pigment ? sci(r.worst.boundary) : "-", r.rss_warm, r.rss_end, r.peak, r.cpu_ms_per_substep, flag_names(r.flags));
    if (!r.failures.empty()) status = 1;
  }
  for (const soak_result& r : results)
    for (const std::string& f : r.failures) fmt::print(stderr, "soak: FAIL {}: {}\n", r.name, f);
  if (status == 0) fmt::print("soak: every run passed\n");
  return status;
} catch (const std::exception& e) {
  fmt::print(stderr, "soak: {}\n", e.what());
  return 2;
}
