#pragma once
// Shared by the scene examples (pollock, flower, logo_into_solvent): command-line flags, the progress
// line, per-stage wall clocks and summary.json; parse_flags() also by the examples with flags of their own
// (viscoelastic_comparison, ink_painting). Not part of the library's API; examples include it with
// target_include_directories(<example> PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common).

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <string_view>

#include <fmt/format.h>
#include <oneapi/tbb/global_control.h>
#include <nlohmann/json.hpp>

#include <paintsph/step_report.hpp>

namespace example {

/// Flags every scene example takes. The example fills in its defaults before parse(); --full switches to
/// the paper-scale values the example supplies in `full_spacing` / `full_duration`.
struct options {
  double spacing = 0.01;        ///< particle spacing, m (--spacing)
  double duration = 1.0;        ///< simulated time, s (--duration)
  double fps = 30;              ///< frames per simulated second (--fps)
  std::filesystem::path out;    ///< output folder (--out)
  bool full = false;            ///< --full: paper-scale run
  double full_spacing = 0.005;  ///< spacing used by --full, m
  double full_duration = 2.0;   ///< duration used by --full, s
  int threads = 0;              ///< worker threads (--threads), 0 = all cores
};

[[noreturn]] inline void usage(std::string_view name, const std::string& why, int code = 2) {
  fmt::print(code == 0 ? stdout : stderr,
             "{}{}usage: {} [--spacing m] [--duration s] [--fps n] [--out folder] [--threads n] [--full]\n"
             "  --full runs at paper scale; explicit --spacing / --duration still win over it.\n",
             why, why.empty() ? "" : "\n", name);
  std::exit(code);
}

inline double parse_positive(std::string_view name, std::string_view flag, const char* text) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v) || v <= 0)
    usage(name, fmt::format("{}: {} needs a positive number, got '{}'", name, flag, text));
  return v;
}

/// Parses the flags into `o` (which holds the example's defaults). Exits with a usage message on bad input.
inline void parse(int argc, char** argv, std::string_view name, options& o) {
  bool spacing_set = false, duration_set = false;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--help" || a == "-h") usage(name, "", 0);
    if (a == "--full") {
      o.full = true;
      continue;
    }
    // Only a known flag takes the next argument, so an unknown last flag is reported as unknown.
    const auto value = [&]() -> const char* {
      if (i + 1 >= argc) usage(name, fmt::format("{}: {} needs a value", name, a));
      return argv[++i];
    };
    if (a == "--spacing") {
      o.spacing = parse_positive(name, a, value());
      spacing_set = true;
    } else if (a == "--duration") {
      o.duration = parse_positive(name, a, value());
      duration_set = true;
    } else if (a == "--fps") {
      o.fps = parse_positive(name, a, value());
    } else if (a == "--out") {
      o.out = value();
    } else if (a == "--threads") {
      const char* v = value();
      const double t = parse_positive(name, a, v);
      if (t != std::floor(t) || t > 1024) usage(name, fmt::format("{}: --threads needs a whole number in [1, 1024], got '{}'", name, v));
      o.threads = static_cast<int>(t);
    } else {
      usage(name, fmt::format("{}: unknown flag {}", name, a));
    }
  }
  if (o.full) {
    if (!spacing_set) o.spacing = o.full_spacing;
    if (!duration_set) o.duration = o.full_duration;
  }
}

/// Walks the flags of an example with its own options: calls on_flag(flag, value) for each, where value()
/// returns the argument after the flag as a std::string (with none, prints "<flag> needs a value" and exits
/// with code 2). on_flag returns false for a flag it does not know: the usage line goes to stderr and the
/// program exits, with code 0 for --help / -h, else 2.
template <class OnFlag>
void parse_flags(int argc, char** argv, std::string_view usage_line, OnFlag&& on_flag) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        fmt::print(stderr, "{} needs a value\n", a);
        std::exit(2);
      }
      return argv[++i];
    };
    if (!on_flag(a, value)) {
      fmt::print(stderr, "usage: {}\n", usage_line);
      std::exit(a == "--help" || a == "-h" ? 0 : 2);
    }
  }
}

/// Limits oneTBB to o.threads workers for the lifetime of the returned object (none when threads == 0).
inline std::unique_ptr<tbb::global_control> limit_threads(const options& o) {
  if (o.threads <= 0) return nullptr;
  return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(o.threads));
}

/// An example's own flag defaults: what `options` holds before parse().
struct defaults {
  double spacing;             ///< particle spacing, m
  double duration;            ///< simulated time, s
  double fps;                 ///< frames per simulated second
  std::filesystem::path out;  ///< output folder
  double full_spacing;        ///< spacing used by --full, m
  double full_duration;       ///< duration used by --full, s
};

/// The parsed flags and the thread limit they set; keep it alive for the whole run.
struct session {
  options opts;                                  ///< the flags, defaults filled in
  std::unique_ptr<tbb::global_control> threads;  ///< the oneTBB limit of --threads (null when threads == 0)
};

/// The common start of a scene example: fills `options` with `d`, parses the flags (exits with a usage
/// message on bad input) and limits oneTBB to --threads workers.
inline session start(int argc, char** argv, std::string_view name, const defaults& d) {
  session s;
  s.opts.spacing = d.spacing;
  s.opts.duration = d.duration;
  s.opts.fps = d.fps;
  s.opts.out = d.out;
  s.opts.full_spacing = d.full_spacing;
  s.opts.full_duration = d.full_duration;
  parse(argc, argv, name, s.opts);
  s.threads = limit_threads(s.opts);
  return s;
}

/// Wall-clock totals per named stage ("simulation", "surface", "render", "output"), s.
class stage_clock {
 public:
  /// Runs f() and adds its wall time to `stage`.
  template <class F>
  void time(const std::string& stage, F&& f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    totals_[stage] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  /// Total wall time of a stage so far, s.
  [[nodiscard]] double total(const std::string& stage) const {
    const auto it = totals_.find(stage);
    return it == totals_.end() ? 0.0 : it->second;
  }
  /// Mean wall time per frame of every stage, s, as JSON.
  [[nodiscard]] nlohmann::json per_frame(std::size_t frames) const {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [k, v] : totals_) j[k] = v / static_cast<double>(std::max<std::size_t>(frames, 1));
    return j;
  }

 private:
  std::map<std::string, double> totals_;
};

/// Solver statistics summed over frames, for summary.json.
struct solver_totals {
  std::size_t substeps = 0, pressure_iterations = 0, max_pressure_iterations = 0, viscosity_iterations = 0;
  double max_density_error = 0, mean_density_error = 0, dt_min = 1e300, dt_max = 0;
  bool any_flag = false;

  void add(const paintsph::step_report& r) {
    substeps += r.substeps;
    pressure_iterations += r.pressure_iterations;
    max_pressure_iterations = std::max(max_pressure_iterations, r.max_pressure_iterations);
    viscosity_iterations += r.viscosity_iterations;
    max_density_error = std::max(max_density_error, static_cast<double>(r.max_density_error));
    mean_density_error = std::max(mean_density_error, static_cast<double>(r.mean_density_error));
    if (r.substeps > 0) {
      dt_min = std::min(dt_min, static_cast<double>(r.dt_min));
      dt_max = std::max(dt_max, static_cast<double>(r.dt_max));
    }
    any_flag = any_flag || r.any_flag();
  }
  [[nodiscard]] nlohmann::json to_json() const {
    return {{"substeps", substeps},
            {"pressure_iterations", pressure_iterations},
            {"pressure_iterations_per_substep", substeps ? static_cast<double>(pressure_iterations) / static_cast<double>(substeps) : 0.0},
            {"max_pressure_iterations", max_pressure_iterations},
            {"viscosity_iterations", viscosity_iterations},
            {"max_density_error", max_density_error},
            {"mean_density_error", mean_density_error},
            {"dt_min_s", substeps ? dt_min : 0.0},
            {"dt_max_s", dt_max},
            {"any_flag", any_flag}};
  }
};

/// Prints the progress line: frame, simulated time, sub-steps, ms per sub-step, ETA.
inline void progress(std::size_t frame, std::size_t frames, double t, const paintsph::step_report& r, double frame_ms, double elapsed_s,
                     std::size_t particles) {
  const double n = static_cast<double>(std::max<std::size_t>(r.substeps, 1));
  const double eta = elapsed_s / static_cast<double>(frame) * static_cast<double>(frames - frame);
  fmt::print("frame {:4d}/{}  t = {:.4f} s  substeps {:4d}  {:7.2f} ms/substep  {:7} particles  ETA {:6.1f} s{}\n", frame, frames, t,
             r.substeps, frame_ms / n, particles, eta, r.any_flag() ? "  [flags set]" : "");
  std::fflush(stdout);
}

/// Writes j (pretty-printed) to path.
inline void write_summary(const std::filesystem::path& path, const nlohmann::json& j) {
  std::ofstream f(path);
  f << j.dump(2) << '\n';
  if (!f) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace example
