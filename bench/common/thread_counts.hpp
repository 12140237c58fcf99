#pragma once
// The --threads flag of the whole-scene benchmarks (bench/scenes/scene_runner.cpp, bench/sweeps/thread_scaling.cpp).
#include <algorithm>
#include <charconv>
#include <cstddef>
#include <stdexcept>
#include <string_view>
#include <vector>

#include <fmt/format.h>

namespace paintsph_bench {

/// Parses a comma-separated list of thread counts ("1,2"), each a whole number in [1, 1024], in the order
/// given. Throws std::invalid_argument naming the list for anything else (an empty list or item, 0, "2x", 2000).
inline std::vector<std::size_t> parse_thread_counts(std::string_view list) {
  std::vector<std::size_t> out;
  std::size_t pos = 0;
  while (pos <= list.size()) {
    const std::size_t comma = std::min(list.find(',', pos), list.size());
    const std::string_view item = list.substr(pos, comma - pos);
    std::size_t v = 0;
    const auto [end, err] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (item.empty() || err != std::errc{} || end != item.data() + item.size() || v < 1 || v > 1024)
      throw std::invalid_argument(fmt::format("--threads {}: each thread count must be a whole number in [1, 1024]", list));
    out.push_back(v);
    pos = comma + 1;
  }
  return out;
}

}  // namespace paintsph_bench
