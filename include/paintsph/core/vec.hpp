#pragma once
/// @file
/// Small vector and matrix types: aliases of Eigen fixed-size types in the library's scalar.

#include <cmath>

#include <Eigen/Core>

#include "paintsph/config.hpp"

PAINTSPH_NAMESPACE_BEGIN

/// A 3D vector (positions in m, velocities in m/s, accelerations in m/s^2, ...).
using vec3 = Eigen::Matrix<real, 3, 1>;
/// A 2D vector (paper and canvas coordinates, m).
using vec2 = Eigen::Matrix<real, 2, 1>;
/// A 3x3 matrix (velocity gradients in 1/s, strains, correction matrices).
using mat3 = Eigen::Matrix<real, 3, 3>;
/// A 3D integer vector (grid cell coordinates).
using ivec3 = Eigen::Matrix<int, 3, 1>;

/// True when every component is finite. Unlike Eigen's allFinite(), it raises no floating-point
/// exception on infinities (x - x on inf is an invalid operation, which the tests trap).
template <class Derived>
[[nodiscard]] bool all_finite(const Eigen::MatrixBase<Derived>& v) noexcept {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!std::isfinite(v.derived().coeff(i))) return false;
  return true;
}

/// Axis-aligned box [lo, hi] in metres.
struct aabb {
  vec3 lo = vec3::Zero();  ///< lower corner, m
  vec3 hi = vec3::Zero();  ///< upper corner, m

  /// True when p lies inside or on the box.
  [[nodiscard]] bool contains(const vec3& p) const noexcept { return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all(); }
  /// Box extent hi - lo, m.
  [[nodiscard]] vec3 size() const noexcept { return hi - lo; }
  /// True when hi >= lo on every axis.
  [[nodiscard]] bool valid() const noexcept { return (hi.array() >= lo.array()).all(); }
  /// The smallest box holding both.
  [[nodiscard]] aabb merged(const aabb& o) const noexcept { return {lo.cwiseMin(o.lo), hi.cwiseMax(o.hi)}; }
  /// This box grown by m on every side.
  [[nodiscard]] aabb inflated(real m) const noexcept { return {lo - vec3::Constant(m), hi + vec3::Constant(m)}; }
};

PAINTSPH_NAMESPACE_END
