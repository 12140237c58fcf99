#pragma once
// Shared by the accuracy-against-cost sweeps in bench/sweeps: the command line (--quick, --out FILE.csv),
// the CSV sink, wall and CPU clocks, the run's precision and the least-squares order of convergence.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "paintsph/config.hpp"

namespace paintsph_bench {

/// The sweeps' common flags: `--quick` (the size scripts/regenerate_charts.sh runs), `--out FILE.csv`
/// (default: CSV on stdout). Anything else is an error.
struct sweep_options {
  bool quick = false;
  std::string out;  ///< empty: stdout

  static sweep_options parse(int argc, char** argv, std::string_view program) {
    sweep_options o;
    for (int i = 1; i < argc; ++i) {
      const std::string_view a = argv[i];
      if (a == "--quick") {
        o.quick = true;
      } else if (a == "--full") {
        o.quick = false;
      } else if (a == "--out" && i + 1 < argc) {
        o.out = argv[++i];
      } else {
        throw std::invalid_argument(fmt::format("unknown flag {} (usage: {} [--quick | --full] [--out FILE.csv])", a, program));
      }
    }
    return o;
  }
};

/// A CSV sink: a file, or stdout. Every row is flushed, so a killed run keeps the rows it finished.
class csv_sink {
 public:
  csv_sink(const std::string& path, std::string_view header) {
    if (!path.empty()) {
      const std::filesystem::path parent = std::filesystem::path(path).parent_path();
      if (!parent.empty()) std::filesystem::create_directories(parent);
      file_ = std::fopen(path.c_str(), "w");
      if (file_ == nullptr) throw std::runtime_error("cannot open " + path + " for writing");
    }
    row(header);
  }
  csv_sink(const csv_sink&) = delete;
  csv_sink& operator=(const csv_sink&) = delete;
  ~csv_sink() {
    if (file_ != nullptr) std::fclose(file_);
  }
  /// Writes one line (no trailing newline needed) and flushes it.
  void row(std::string_view line) {
    std::FILE* f = file_ != nullptr ? file_ : stdout;
    fmt::print(f, "{}\n", line);
    std::fflush(f);
  }

 private:
  std::FILE* file_ = nullptr;
};

/// "float" or "double": the precision the library (and so this program) was built with.
inline const char* precision_name() { return paintsph::is_double_precision ? "double" : "float"; }

/// Wall time and process CPU time (all threads, std::clock) since construction, ms. On a shared machine the
/// wall time includes other people's work; the CPU time is the program's own cost.
class stopwatch {
 public:
  stopwatch() : wall0_(std::chrono::steady_clock::now()), cpu0_(std::clock()) {}
  [[nodiscard]] double wall_ms() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall0_).count();
  }
  [[nodiscard]] double cpu_ms() const { return 1e3 * static_cast<double>(std::clock() - cpu0_) / CLOCKS_PER_SEC; }

 private:
  std::chrono::steady_clock::time_point wall0_;
  std::clock_t cpu0_;
};

/// Least-squares slope of log(error) against log(spacing): the observed order of convergence (NaN for
/// fewer than two usable points; points with error <= 0 are skipped).
inline double convergence_order(const std::vector<double>& spacing, const std::vector<double>& error) {
  std::vector<double> lx, ly;
  for (std::size_t i = 0; i < spacing.size() && i < error.size(); ++i)
    if (spacing[i] > 0 && error[i] > 0) {
      lx.push_back(std::log(spacing[i]));
      ly.push_back(std::log(error[i]));
    }
  if (lx.size() < 2) return std::nan("");
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < lx.size(); ++i) {
    mx += lx[i];
    my += ly[i];
  }
  mx /= static_cast<double>(lx.size());
  my /= static_cast<double>(ly.size());
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < lx.size(); ++i) {
    sxy += (lx[i] - mx) * (ly[i] - my);
    sxx += (lx[i] - mx) * (lx[i] - mx);
  }
  return sxx > 0 ? sxy / sxx : std::nan("");
}

}  // namespace paintsph_bench
