#pragma once
// Shared by the io tests: a fresh temporary folder per test case and a small particle set.

#include <cstdio>
#include <filesystem>
#include <random>
#include <string>

#include "paintsph/core/particle_set.hpp"

namespace io_test {

/// A folder under the system temp dir, removed when the object goes away.
struct temp_dir {
  std::filesystem::path path;
  explicit temp_dir(const std::string& name) : path(std::filesystem::temp_directory_path() / ("paintsph_io_test_" + name)) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~temp_dir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  temp_dir(const temp_dir&) = delete;
  temp_dir& operator=(const temp_dir&) = delete;
};

/// The bytes of a file (C stdio: istreambuf_iterator trips -Wnull-dereference in GCC 12).
inline std::string read_bytes(const std::filesystem::path& p) {
  std::string out;
  std::FILE* f = std::fopen(p.c_str(), "rb");
  if (f == nullptr) return out;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof(buf), f)) > 0) out.append(buf, n);
  std::fclose(f);
  return out;
}

/// n particles with every field filled with distinct values; K pigments.
inline paintsph::particle_set sample_particles(std::size_t n, std::size_t K) {
  using paintsph::real;
  paintsph::particle_set set(K);
  std::mt19937 rng(11);
  std::uniform_real_distribution<real> u(real(-1), real(1));
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = set.add(paintsph::vec3(u(rng), u(rng), u(rng)), real(1e-6), static_cast<std::uint16_t>(i % 3));
    set.velocities()[k] = paintsph::vec3(u(rng), u(rng), u(rng));
    set.densities()[k] = real(1000) + u(rng);
    set.pressures()[k] = real(50) * (u(rng) + real(1));
    for (auto& c : set.concentration(k)) c = (u(rng) + real(1)) / real(2);
  }
  return set;
}

}  // namespace io_test
