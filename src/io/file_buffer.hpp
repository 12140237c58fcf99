#pragma once
// Internal: whole-file output and input through one buffer, with io_error messages naming the path.

#include <bit>
#include <cerrno>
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

/// Where a writer puts its output before it is complete: a sibling temporary file that replace_with() renames
/// over `path`, so that a failed write never clobbers a file already at `path`. Paths that exist and are not
/// regular files (/dev/stdout, a FIFO, a symlink) are written directly. Creates missing parent folders.
struct staged_output {
  std::filesystem::path target, temp;
  explicit staged_output(const std::filesystem::path& path) : target(path), temp(path) {
    if (path.has_parent_path()) {
      std::error_code ec;
      std::filesystem::create_directories(path.parent_path(), ec);
    }
    std::error_code ec;
    const auto st = std::filesystem::symlink_status(path, ec);  // a symlink is written through, not replaced
    if (!std::filesystem::exists(st) || std::filesystem::is_regular_file(st)) temp += ".partial";
  }
  /// Opens the file to write to (the temporary one); throws io_error naming the target on failure.
  [[nodiscard]] std::FILE* open() const {
    std::error_code ec;
    if (std::filesystem::is_directory(target, ec))
      throw io_error(fmt::format("cannot open {} for writing: {}", target.string(), std::strerror(EISDIR)));
    std::FILE* f = std::fopen(temp.c_str(), "wb");
    if (f == nullptr) throw io_error(fmt::format("cannot open {} for writing: {}", target.string(), std::strerror(errno)));
    return f;
  }
  /// Moves the complete temporary file over the target; throws io_error (removing the temporary file) on failure.
  void commit() const {
    if (temp == target) return;
    std::error_code ec;
    std::filesystem::rename(temp, target, ec);
    if (ec) {
      discard();
      throw io_error(fmt::format("cannot write {}: {}", target.string(), ec.message()));
    }
  }
  /// Removes the temporary file after a failed write (the target is left as it was).
  void discard() const noexcept {
    if (temp == target) return;
    std::error_code ec;
    std::filesystem::remove(temp, ec);
  }
};

/// Writes `data` to `path` through a staged_output (a failed write leaves an existing file untouched), creating
/// missing parent folders. Throws io_error naming the path and reason.
inline void write_file(const std::filesystem::path& path, std::string_view data) {
  const staged_output out(path);
  std::FILE* f = out.open();
  const std::size_t n = std::fwrite(data.data(), 1, data.size(), f);
  const int err = n == data.size() ? 0 : errno;
  const bool closed = std::fclose(f) == 0;
  if (n != data.size() || !closed) {
    const int why = err != 0 ? err : errno;
    out.discard();
    throw io_error(n == data.size()
                       ? fmt::format("cannot write {}: {} (when flushing and closing it)", path.string(), std::strerror(why))
                       : fmt::format("cannot write {}: {} (wrote {} of {} bytes)", path.string(), std::strerror(why), n, data.size()));
  }
  out.commit();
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
