#pragma once
/// @file
/// state_writer and state_reader: the binary form of a simulation's state (basic_simulation::save_state and
/// restore_state). A stateful part lists what it carries from one sub-step to the next once, in a member
///
///   template <class Archive> void state(Archive& a) { a(kappa_by_id_, stats_); }
///
/// which the writer calls to append and the reader to load, so the two directions cannot disagree. Values are
/// written as their bytes (trivially copyable types, and Eigen's fixed-size vectors and matrices), vectors as a
/// 64-bit count and then the elements. The format is for checkpoints of the same build (byte order, precision
/// and the policy bundle are checked by the simulation's header), not for exchange between machines.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include <fmt/format.h>

#include "paintsph/core/error.hpp"
#include "paintsph/core/vec.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace detail {
/// A value stored as its bytes: a scalar or enum; a trivially copyable class whose bytes are all value bytes
/// (unique object representations, or a class of scalars that says so with `static constexpr bool state_packed =
/// true` beside a static_assert on its size); or an Eigen fixed-size matrix of real without padding. A class with
/// padding lists its members in state() instead: padding bytes are indeterminate, and a saved buffer must be the
/// same bytes for the same state (tests/simulation/checkpoint_test.cpp compares buffers).
template <class T>
concept state_bytes = std::is_arithmetic_v<T> || std::is_enum_v<T> ||
                      (std::is_trivially_copyable_v<T> &&
                       (std::has_unique_object_representations_v<T> || requires { requires T::state_packed; })) ||
                      (requires {
                        typename T::Scalar;
                        T::SizeAtCompileTime;
                      } &&
                       sizeof(T) == static_cast<std::size_t>(T::SizeAtCompileTime) * sizeof(typename T::Scalar));
}  // namespace detail

/// Appends state to a byte buffer (see the file comment).
class state_writer {
 public:
  /// Appends to `out` (its contents are kept; the buffer's capacity is reused, so a kept buffer stops allocating).
  explicit state_writer(std::vector<std::byte>& out) noexcept : out_(out) {}

  /// Writes each argument in turn.
  template <class... T>
  void operator()(const T&... v) {
    (put(v), ...);
  }

 private:
  template <detail::state_bytes T>
  void put(const T& v) {
    bytes(&v, sizeof(T));
  }
  template <detail::state_bytes T, class Alloc>
  void put(const std::vector<T, Alloc>& v) {
    const std::uint64_t n = v.size();
    bytes(&n, sizeof n);
    bytes(v.data(), v.size() * sizeof(T));
  }
  template <class T>
  requires requires(T& t, state_writer& w) { t.state(w); }
  void put(const T& v) {
    const_cast<T&>(v).state(*this);  // state() lists the members; the writer only reads them
  }
  void bytes(const void* p, std::size_t n) {
    const std::size_t at = out_.size();
    out_.resize(at + n);
    if (n > 0) std::memcpy(out_.data() + at, p, n);
  }

  std::vector<std::byte>& out_;
};

/// Reads state written by state_writer, in the same order (see the file comment). Throws config_error naming
/// "checkpoint" when the data ends early or a count cannot fit in what is left.
class state_reader {
 public:
  /// Reads from `data`, which must outlive the reader.
  explicit state_reader(std::span<const std::byte> data) noexcept : data_(data) {}

  /// Reads each argument in turn.
  template <class... T>
  void operator()(T&... v) {
    (get(v), ...);
  }
  /// Bytes not read yet.
  [[nodiscard]] std::size_t remaining() const noexcept { return data_.size() - at_; }

 private:
  template <detail::state_bytes T>
  void get(T& v) {
    bytes(&v, sizeof(T));
  }
  template <detail::state_bytes T, class Alloc>
  void get(std::vector<T, Alloc>& v) {
    std::uint64_t n = 0;
    bytes(&n, sizeof n);
    if (n > remaining() / (sizeof(T) > 0 ? sizeof(T) : 1))
      PAINTSPH_THROW config_error("checkpoint", fmt::format("an array of {} elements of {} bytes at byte {}", n, sizeof(T), at_),
                                  fmt::format("at most the {} bytes left in the data", remaining()));
    v.resize(static_cast<std::size_t>(n));
    bytes(v.data(), v.size() * sizeof(T));
  }
  template <class T>
  requires requires(T& t, state_reader& r) { t.state(r); }
  void get(T& v) { v.state(*this); }
  void bytes(void* p, std::size_t n) {
    if (n > remaining())
      PAINTSPH_THROW config_error("checkpoint", fmt::format("{} bytes, which end before byte {}", data_.size(), at_ + n),
                                  "a complete checkpoint from save_state()");
    if (n > 0) std::memcpy(p, data_.data() + at_, n);
    at_ += n;
  }

  std::span<const std::byte> data_;
  std::size_t at_ = 0;
};

PAINTSPH_NAMESPACE_END
