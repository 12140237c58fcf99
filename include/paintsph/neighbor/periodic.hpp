#pragma once
/// @file
/// periodic_box: the periodic axes of a simulation box, with the minimum-image separation and the wrap of
/// positions into the box that the neighbour search, the simulation and every pair loop share.
///
/// On a periodic axis of extent L a particle at x and its images at x + n L are the same particle: positions are
/// kept in [lo, hi) and the separation of two particles is the shortest image, |d| <= L / 2. On the other axes
/// nothing changes; with no periodic axis separation() is a - b plus one branch that is always false.

#include <array>
#include <cmath>

#include "paintsph/core/vec.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace neighbor {

/// Which axes of a box are periodic (x, y, z).
using periodic_axes = std::array<bool, 3>;

/// The periodic axes of a box and their extents.
struct periodic_box {
  periodic_axes axes{};        ///< true on a periodic axis
  vec3 lo = vec3::Zero();      ///< lower corner of the box, m
  vec3 hi = vec3::Zero();      ///< upper corner of the box, m
  vec3 extent = vec3::Zero();  ///< hi - lo on a periodic axis, 0 on the others, m
  bool any = false;            ///< some axis is periodic

  /// The periodic box of `domain` with the periodic axes `p`.
  [[nodiscard]] static periodic_box make(const aabb& domain, const periodic_axes& p) noexcept {
    periodic_box b;
    b.axes = p;
    b.lo = domain.lo;
    b.hi = domain.hi;
    for (int a = 0; a < 3; ++a) {
      b.extent[a] = p[static_cast<std::size_t>(a)] ? domain.hi[a] - domain.lo[a] : real(0);
      b.any = b.any || p[static_cast<std::size_t>(a)];
    }
    return b;
  }

  /// Separation a - b, m, replaced on each periodic axis by the shortest image (|d| <= extent / 2). Both points
  /// are expected inside the box on the periodic axes (then one correction per axis is enough).
  [[nodiscard]] vec3 separation(const vec3& a, const vec3& b) const noexcept {
    if (!any) [[likely]]
      return a - b;
    return wrapped_separation(a, b);
  }

  /// a - b, m, with min_image() applied (kept out of line, so that the non-periodic path of separation() stays one
  /// compare and a subtraction in the pair loops).
  [[nodiscard]] [[gnu::noinline]] vec3 wrapped_separation(const vec3& a, const vec3& b) const noexcept {
    vec3 d = a - b;
    min_image(d);
    return d;
  }

  /// Replaces d, m, by its shortest image on the periodic axes.
  void min_image(vec3& d) const noexcept {
    for (int a = 0; a < 3; ++a) {
      if (!axes[static_cast<std::size_t>(a)]) continue;
      const real l = extent[a], half = real(0.5) * l;
      if (d[a] > half) {
        d[a] -= l;
      } else if (d[a] < -half) {
        d[a] += l;
      }
    }
  }

  /// Coordinate x, m, wrapped into [lo, hi) of axis a (which must be periodic); NaN stays NaN.
  [[nodiscard]] real wrap_coordinate(real x, int a) const noexcept {
    const real l0 = lo[a], h0 = hi[a];
    if (x >= l0 && x < h0) return x;
    if (!std::isfinite(x)) return x;
    const real l = extent[a];
    const real t = x - l0;
    real r = l0 + (t - l * std::floor(t / l));
    if (r >= h0 || r < l0) r = l0;  // rounding at the faces
    return r;
  }

  /// p, m, wrapped into the box on the periodic axes (unchanged on the others).
  [[nodiscard]] vec3 wrap(const vec3& p) const noexcept {
    vec3 q = p;
    for (int a = 0; a < 3; ++a)
      if (axes[static_cast<std::size_t>(a)]) q[a] = wrap_coordinate(p[a], a);
    return q;
  }
};

}  // namespace neighbor

PAINTSPH_NAMESPACE_END
