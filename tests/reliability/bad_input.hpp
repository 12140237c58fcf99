#pragma once
// Shared helpers of the bad-input corpus: a case is a call that must throw a clear error, checked by
// what its message names (the field, the rejected value and, for config_error, the valid range).

#include <catch2/catch.hpp>

#include <cstdint>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "io/io_test_util.hpp"
#include "paintsph/core/error.hpp"

namespace bad_input {

/// One bad input: `call` must throw E whose message contains `field` and `value` (and, for a
/// config_error, the word "expected" that introduces the valid range; `range` when non-empty).
struct bad_case {
  std::string name;            ///< what is wrong, for the report
  std::function<void()> call;  ///< the rejected call
  std::string field;           ///< text the message must contain: the field's name
  std::string value;           ///< text the message must contain: the value (or, for I/O, the reason)
  std::string range = {};      ///< text the message must contain: the valid range (optional)
};

/// Runs every case and checks its error; returns how many cases ran.
template <class E>
std::size_t run(const std::vector<bad_case>& cases) {
  for (const bad_case& c : cases) {
    INFO("case: " << c.name);
    std::string message;
    bool right_type = false;
    try {
      c.call();
    } catch (const E& e) {
      message = e.what();
      right_type = true;
    } catch (const std::exception& e) {
      message = std::string("wrong exception type: ") + e.what();
    } catch (...) {
      message = "a non-standard exception";
    }
    INFO("message: " << message);
    CHECK(right_type);
    if (!right_type) continue;
    CHECK(message.find(c.field) != std::string::npos);
    CHECK(message.find(c.value) != std::string::npos);
    if constexpr (std::is_same_v<E, paintsph::config_error>) CHECK(message.find("expected") != std::string::npos);
    if (!c.range.empty()) CHECK(message.find(c.range) != std::string::npos);
  }
  return cases.size();
}

/// A fresh, empty folder for one test's files.
inline std::filesystem::path scratch_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("paintsph_bad_input_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

/// The bytes of a file ("" when missing).
using io_test::read_bytes;

/// NaN and infinity in the library's scalar type.
inline constexpr paintsph::real qnan = std::numeric_limits<paintsph::real>::quiet_NaN();
inline constexpr paintsph::real pinf = std::numeric_limits<paintsph::real>::infinity();

/// Writes bytes to a file.
inline void put_bytes(const std::filesystem::path& p, const std::string& data) {
  std::ofstream f(p, std::ios::binary);
  f.write(data.data(), static_cast<std::streamsize>(data.size()));
}

/// A binary little-endian PLY file: the header lines (elements and properties) between the format line and
/// end_header, then `body`.
inline std::string ply(const std::string& header_lines, const std::string& body = "") {
  return "ply\nformat binary_little_endian 1.0\n" + header_lines + "end_header\n" + body;
}

/// The bytes of the values in v, in memory order (little-endian PLY bodies).
template <class T>
std::string bytes(std::initializer_list<T> v) {
  std::string out;
  for (const T x : v) out.append(reinterpret_cast<const char*>(&x), sizeof(T));
  return out;
}

/// v as 4 big-endian bytes (PNG lengths and sizes).
inline std::string be32(std::uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8), static_cast<char>(v)};
}

}  // namespace bad_input
