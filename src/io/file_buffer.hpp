#pragma once
// Internal: whole-file output and input through one buffer, with io_error messages naming the path.

#include <bit>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <system_error>

#include "paintsph/core/error.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace io::detail {

/// Appends the little-endian bytes of a trivially copyable value.
template <class T>
void put(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  }
  out.append(b, sizeof(T));
}

/// Reads a little-endian value at p.
template <class T>
T get(const char* p) {
  char b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  }
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

/// Writes `data` to `path`, creating missing parent folders. Throws io_error naming the path and reason.
inline void write_file(const std::filesystem::path& path, std::string_view data) {
  if (path.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(path.parent_path(), ec);
  }
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) throw io_error(fmt::format("cannot open {} for writing: {}", path.string(), std::strerror(errno)));
  const std::size_t n = std::fwrite(data.data(), 1, data.size(), f);
  const int err = n == data.size() ? 0 : errno;
  const bool closed = std::fclose(f) == 0;
  if (n != data.size() || !closed)
    throw io_error(
        fmt::format("cannot write {}: {} (wrote {} of {} bytes)", path.string(), std::strerror(err != 0 ? err : errno), n, data.size()));
}

/// Reads the whole file. Throws io_error naming the path when it is missing or unreadable.
inline std::string read_file(const std::filesystem::path& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw io_error(fmt::format("cannot open {}: {}", path.string(), std::strerror(errno)));
  std::string data;
  char buf[1 << 16];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof(buf), f)) > 0) data.append(buf, n);
  const bool bad = std::ferror(f) != 0;
  std::fclose(f);
  if (bad) throw io_error(fmt::format("cannot read {}: read error", path.string()));
  return data;
}

}  // namespace io::detail

PAINTSPH_NAMESPACE_END
