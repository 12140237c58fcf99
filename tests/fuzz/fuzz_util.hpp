#pragma once
// Shared helpers of the libFuzzer targets: the readers take a path, so each input is written to an in-memory
// scratch file first; a clear error (io_error, config_error) is an expected outcome, anything else escapes and
// libFuzzer reports it as a crash (std::bad_alloc included: sizes must be checked before allocating).

#include <sys/mman.h>
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "paintsph/core/error.hpp"
#include "paintsph/core/vec.hpp"

namespace fuzz {

/// Writes the input to a scratch file of this process and returns its path. The file is a memfd read through
/// /proc/self/fd (in memory: rewriting a file on disk for every input made ext4 flush it, 30x slower). Aborts
/// when it cannot (a broken harness must not look like a clean run).
inline const std::filesystem::path& write_input(const char* target, const std::uint8_t* data, std::size_t size) {
  static const int fd = ::memfd_create(target, 0);
  static const std::filesystem::path path = "/proc/self/fd/" + std::to_string(fd);
  std::size_t done = 0;
  bool ok = fd >= 0 && ::ftruncate(fd, 0) == 0;
  while (ok && done < size) {
    const ssize_t n = ::pwrite(fd, data + done, size - done, static_cast<off_t>(done));
    ok = n > 0;
    if (ok) done += static_cast<std::size_t>(n);
  }
  if (!ok) {
    std::perror("paintsph fuzz: memfd");
    std::abort();
  }
  return path;
}

/// PAINTSPH_FUZZ_VERBOSE set: clear_error prints each input's outcome (to check what a corpus file reaches).
inline bool verbose() {
  static const bool v = std::getenv("PAINTSPH_FUZZ_VERBOSE") != nullptr;
  return v;
}

/// Runs `call`; an io_error or config_error is a clear error (true), any other exception escapes.
template <class F>
bool clear_error(F&& call) {
  try {
    call();
    if (verbose()) std::fprintf(stderr, "paintsph fuzz: ok\n");
    return false;
  } catch (const paintsph::io_error& e) {
    if (verbose()) std::fprintf(stderr, "paintsph fuzz: io_error: %s\n", e.what());
    return true;
  } catch (const paintsph::config_error& e) {
    if (verbose()) std::fprintf(stderr, "paintsph fuzz: config_error: %s\n", e.what());
    return true;
  }
}

/// Aborts with a message when `ok` is false: a reader returned something its documentation rules out.
inline void require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "paintsph fuzz: %s\n", what);
    std::abort();
  }
}

/// True when every component is finite.
inline bool finite(const paintsph::vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

}  // namespace fuzz
