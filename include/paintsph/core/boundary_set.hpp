#pragma once
/// @file
/// Boundary particles (walls and paper) after Akinci et al. 2012: each carries a volume psi that enters
/// the fluid density and the pressure and viscous forces. Paper particles also keep the pigment that
/// liquid deposited on them and how much liquid they hold.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "paintsph/core/vec.hpp"

PAINTSPH_NAMESPACE_BEGIN

/// Kind of a boundary particle.
enum class boundary_kind : std::uint8_t { wall = 0, paper = 1 };

/// Structure-of-arrays boundary storage. Boundaries are static unless a user moves them (then set their
/// velocity so viscous coupling sees the motion, e.g. a Couette plate).
struct boundary_set {
  std::vector<vec3> positions;        ///< m
  std::vector<vec3> velocities;       ///< m/s (used by viscous coupling; positions are not integrated)
  std::vector<real> volumes;          ///< Akinci psi, m^3
  std::vector<boundary_kind> kinds;   ///< wall or paper
  std::vector<std::uint16_t> papers;  ///< index into the paper materials (paper particles only)
  /// pigment deposited on each particle, kg, pigment_count per particle; double in both precisions, so that many
  /// small deposits conserve pigment (in float it drifted by 8e-6 relative in 4,000 sub-steps)
  std::vector<double> deposited;
  std::vector<real> wetness;      ///< liquid volume held by each paper particle, m^3
  std::size_t pigment_count = 0;  ///< K

  /// Lists the set's state for state_writer and state_reader (core/state_archive.hpp).
  template <class Archive>
  void state(Archive& a) {
    a(pigment_count, positions, velocities, volumes, kinds, papers, deposited, wetness);
  }
  /// True when every array holds size() entries (deposited size() * pigment_count).
  [[nodiscard]] bool consistent() const noexcept {
    const std::size_t n = size();
    return velocities.size() == n && volumes.size() == n && kinds.size() == n && papers.size() == n && wetness.size() == n &&
           deposited.size() == n * pigment_count;
  }
  /// Number of boundary particles.
  [[nodiscard]] std::size_t size() const noexcept { return positions.size(); }
  /// Appends one particle; its volume is computed later by compute_boundary_volumes.
  void add(const vec3& p, boundary_kind kind, std::uint16_t paper = 0) {
    positions.push_back(p);
    velocities.push_back(vec3::Zero());
    volumes.push_back(0);
    kinds.push_back(kind);
    papers.push_back(paper);
    deposited.resize(deposited.size() + pigment_count, 0.0);
    wetness.push_back(0);
  }
};

PAINTSPH_NAMESPACE_END
