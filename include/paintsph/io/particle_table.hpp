#pragma once
/// @file
/// Which per-particle attributes a particle file carries, and the plain table a reader returns.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "paintsph/core/particle_set.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace io {

/// Attributes to write besides the position (always written).
struct particle_fields {
  bool velocity = false;        ///< vx vy vz, m/s
  bool density = false;         ///< kg/m^3
  bool pressure = false;        ///< Pa
  bool concentrations = false;  ///< c0 .. c(K-1), dimensionless (K = pigment_count())
  bool material = false;        ///< material index (uint16)
  bool id = false;              ///< stable particle id (uint32)

  /// Every attribute.
  [[nodiscard]] static particle_fields all() noexcept { return {true, true, true, true, true, true}; }
};

/// Particles as read back from a file: one vector per attribute, empty when the file lacks it.
struct particle_table {
  std::size_t pigments = 0;              ///< concentrations per particle (K)
  std::vector<vec3> positions;           ///< m
  std::vector<vec3> velocities;          ///< m/s
  std::vector<real> densities;           ///< kg/m^3
  std::vector<real> pressures;           ///< Pa
  std::vector<real> concentrations;      ///< K per particle, particle-major
  std::vector<std::uint16_t> materials;  ///< material indices
  std::vector<std::uint32_t> ids;        ///< stable ids

  /// Number of particles.
  [[nodiscard]] std::size_t size() const noexcept { return positions.size(); }
};

}  // namespace io

PAINTSPH_NAMESPACE_END
