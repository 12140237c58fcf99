#pragma once
/// @file
/// state_hash: a 64-bit fingerprint of a simulation's whole state, to check determinism (the same scene
/// gives the same bits for any thread count, build type or sanitizer) and to notice when a change of the
/// code changes results (bench/scenes/scene_runner --validate-hash compares it with committed values).
///
/// The hash is 64-bit FNV-1a (Fowler-Noll-Vo) over a canonical byte stream: integers and the bit patterns
/// of floating-point values are fed least significant byte first, so the value depends neither on the
/// host's byte order nor on struct padding. std::hash is not used: its values are unspecified and differ
/// between standard libraries and versions. FNV-1a is not cryptographic; its job is to notice any changed
/// bit (it is bitwise: +0 and -0 differ, and so do NaN payloads).
///
/// What state_hash(sim) covers, in this order (each part preceded by a tag, each array by its length):
///  - the simulated time, sim.time(), s;
///  - every field of the fluid particle_set, as listed by particle_set::for_each_field (so a field added
///    there is hashed without touching this file), with the particles in ascending stable-id order: the
///    periodic cell-order sort of the particles does not change the hash, any changed value does;
///  - every array of the boundary_set (positions, velocities, volumes, kinds, papers, deposited pigment,
///    wetness) in storage order (boundary particles are never reordered);
///  - the absorption policy's paper_map (pigment, residue, wetness and its placement), when the
///    simulation's absorption policy keeps one (absorption::lucas_washburn).
/// Not covered: scratch state of the policies (warm starts, neighbour lists, statistics). Combine further
/// state (an ink canvas, say) with hash_simulation() and hash_append() on one fnv1a_64.
///
/// The bits of a run depend on the compiler, its flags and the precision: -DPAINTSPH_NATIVE (FMA
/// contraction), another compiler or another libm can change them, so committed hashes hold for one
/// toolchain configuration.

#include <algorithm>
#include <bit>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <span>
#include <string_view>
#include <type_traits>
#include <vector>

#include "paintsph/absorption/paper_map.hpp"
#include "paintsph/core/boundary_set.hpp"
#include "paintsph/core/particle_set.hpp"
#include "paintsph/core/vec.hpp"

PAINTSPH_NAMESPACE_BEGIN

/// Incremental 64-bit FNV-1a hash.
class fnv1a_64 {
 public:
  static constexpr std::uint64_t offset_basis = 0xcbf29ce484222325ULL;  ///< the FNV-1a 64-bit initial value
  static constexpr std::uint64_t prime = 0x100000001b3ULL;              ///< the FNV 64-bit prime

  /// Feeds one byte.
  constexpr void byte(std::uint8_t b) noexcept { h_ = (h_ ^ b) * prime; }
  /// Feeds n bytes in memory order (for data that is already a byte stream, e.g. text).
  void bytes(const void* data, std::size_t n) noexcept {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) byte(p[i]);
  }
  /// Feeds an unsigned integer of `width` bytes (1 to 8), least significant byte first.
  constexpr void integer(std::uint64_t v, std::size_t width = 8) noexcept {
    for (std::size_t k = 0; k < width; ++k) byte(static_cast<std::uint8_t>(v >> (8 * k)));
  }
  /// Feeds a string's length and its characters (a tag that separates the parts of a stream).
  void text(std::string_view s) noexcept {
    integer(s.size());
    bytes(s.data(), s.size());
  }
  /// The hash of everything fed so far.
  [[nodiscard]] constexpr std::uint64_t value() const noexcept { return h_; }

 private:
  std::uint64_t h_ = offset_basis;
};

/// Feeds a float's bit pattern (4 bytes).
inline void hash_append(fnv1a_64& h, float v) noexcept { h.integer(std::bit_cast<std::uint32_t>(v), 4); }
/// Feeds a double's bit pattern (8 bytes).
inline void hash_append(fnv1a_64& h, double v) noexcept { h.integer(std::bit_cast<std::uint64_t>(v), 8); }
/// Feeds an integer (sizeof(T) bytes, two's complement, least significant first).
template <std::integral T>
void hash_append(fnv1a_64& h, T v) noexcept {
  h.integer(static_cast<std::uint64_t>(static_cast<std::make_unsigned_t<T>>(v)), sizeof(T));
}
/// Feeds an enumeration's underlying value.
template <class T>
requires std::is_enum_v<T>
void hash_append(fnv1a_64& h, T v) noexcept { hash_append(h, static_cast<std::underlying_type_t<T>>(v)); }
/// Feeds a fixed-size Eigen vector or matrix, coefficient by coefficient in storage order.
template <class T, int R, int C, int O, int MR, int MC>
void hash_append(fnv1a_64& h, const Eigen::Matrix<T, R, C, O, MR, MC>& m) noexcept {
  for (Eigen::Index i = 0; i < m.size(); ++i) hash_append(h, m.data()[i]);
}
/// Feeds the six components of a symmetric tensor (xx, yy, zz, xy, xz, yz).
inline void hash_append(fnv1a_64& h, const sym3& s) noexcept {
  for (const real c : {s.xx, s.yy, s.zz, s.xy, s.xz, s.yz}) hash_append(h, c);
}
/// Feeds an array: its length, then every element.
template <class T>
void hash_append(fnv1a_64& h, std::span<const T> values) noexcept {
  h.integer(values.size());
  for (const T& v : values) hash_append(h, v);
}
/// Feeds a vector as an array.
template <class T>
void hash_append(fnv1a_64& h, const std::vector<T>& values) noexcept {
  hash_append(h, std::span<const T>(values));
}

/// Feeds every registered field of a particle set (particle_set::for_each_field), particles in ascending
/// stable-id order, so that reordering the set leaves the hash unchanged.
inline void hash_append(fnv1a_64& h, const particle_set& p) {
  const auto ids = p.ids();
  std::vector<std::uint32_t> order(p.size());
  std::iota(order.begin(), order.end(), std::uint32_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return ids[a] < ids[b]; });
  h.text("particle_set");
  h.integer(p.size());
  h.integer(p.pigment_count());
  // for_each_field has no const overload; this visitor only reads the fields.
  const_cast<particle_set&>(p).for_each_field([&](std::string_view name, const auto& field, std::size_t per_particle) {
    h.text(name);
    h.integer(per_particle);
    h.integer(field.size());
    for (const std::uint32_t i : order)
      for (std::size_t c = 0; c < per_particle; ++c) hash_append(h, field[static_cast<std::size_t>(i) * per_particle + c]);
  });
}

/// Feeds every array of a boundary set, in storage order.
inline void hash_append(fnv1a_64& h, const boundary_set& b) {
  h.text("boundary_set");
  h.integer(b.pigment_count);
  hash_append(h, b.positions);
  hash_append(h, b.velocities);
  hash_append(h, b.volumes);
  hash_append(h, b.kinds);
  hash_append(h, b.papers);
  hash_append(h, b.deposited);
  hash_append(h, b.wetness);
}

/// Feeds a paper map: its placement, resolution, its three layers and its dried pigment layers (only when there are any,
/// so a map that was never sealed hashes as before glazing existed).
inline void hash_append(fnv1a_64& h, const absorption::paper_map& m) {
  h.text("paper_map");
  const absorption::paper_map_spec& s = m.spec();
  hash_append(h, s.origin);
  hash_append(h, s.cell);
  hash_append(h, s.columns);
  hash_append(h, s.rows);
  hash_append(h, s.surface_y);
  h.integer(m.pigment_count());
  hash_append(h, m.pigment());
  hash_append(h, m.residue());
  hash_append(h, m.wetness());
  if (m.dried_layers() == 0) return;
  h.integer(m.dried_layers());
  for (std::size_t i = 0; i < m.dried_layers(); ++i) hash_append(h, m.dried_layer(i));
}

/// Feeds a simulation's state (see the file comment for what it covers). Sim is a basic_simulation.
template <class Sim>
void hash_simulation(fnv1a_64& h, const Sim& sim) {
  h.text("paintsph state v1");
  hash_append(h, sim.time());
  hash_append(h, sim.particles());
  hash_append(h, sim.boundary());
  if constexpr (requires { sim.absorption_policy().map(); }) {
    const absorption::paper_map& m = sim.absorption_policy().map();
    h.integer(m.valid() ? 1 : 0, 1);
    if (m.valid()) hash_append(h, m);
  }
}

/// The 64-bit hash of a simulation's state (see the file comment). Sim is a basic_simulation.
template <class Sim>
[[nodiscard]] std::uint64_t state_hash(const Sim& sim) {
  fnv1a_64 h;
  hash_simulation(h, sim);
  return h.value();
}

PAINTSPH_NAMESPACE_END
