#pragma once
/// @file
/// Shapes that the builder samples into particles: box, sphere, cylinder, their union, hollow containers,
/// and explicit point lists (used by image masks). Sampling puts particles on a cubic lattice of the
/// simulation spacing, optionally jittered.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "paintsph/core/vec.hpp"

PAINTSPH_NAMESPACE_BEGIN

/// A region of space: an inside test over a bounding box, or an explicit list of points.
struct shape {
  std::string name = "shape";               ///< label used in error messages
  aabb bounds;                              ///< bounding box, m
  std::function<bool(const vec3&)> inside;  ///< inside test (unused when points is non-empty)
  std::vector<vec3> points;                 ///< explicit particle positions, m (sampling skipped when non-empty)
  /// Optional own lattice: the points for a spacing (m). When set, sample() uses it instead of the lattice
  /// centred in `bounds` (`inside` then only answers containment queries). Containers use it so that
  /// every wall layer sits exactly (k + 1/2) spacings outside its inner face.
  std::function<std::vector<vec3>(real spacing)> lattice;
};

namespace shapes {

/// Most points sample() makes for one shape (and image_mask() for one image). sample() counts before it
/// allocates: an inside-test shape counts every lattice point of its bounding box (it visits them all), a
/// container its wall lattice; over this limit it throws config_error naming the shape instead of running
/// out of memory. simulation_settings::max_particles bounds a whole scene.
inline constexpr std::size_t max_points = 100'000'000;

/// Solid box [lo, hi], m.
shape box(const vec3& lo, const vec3& hi);
/// Solid sphere, m.
shape sphere(const vec3& centre, real radius);
/// Solid cylinder along +y from base centre, m.
shape cylinder(const vec3& base_centre, real radius, real height);
/// Union of shapes (a point is inside if it is inside any).
shape union_of(std::vector<shape> parts);
/// A container: the walls of thickness `wall` (m, finite, >= 0; at least one layer is sampled) around the inner box [lo, hi], m; open at
/// the top (+y) when open_top is true. Fluid goes inside [lo, hi]; use it with add_wall. Sampled on its own lattice: per axis the interior
/// [lo, hi] is sampled like a box (centred), and the wall layers sit at lo - (k + 1/2) s and hi + (k + 1/2) s, k < max(1, floor(wall / s)),
/// so a fluid box filling the interior is between s and 1.5 s from every wall whatever the spacing (a lattice centred in the outer bounds
/// put the wall anywhere within 0.5 s of the inner face when the size is not a whole number of spacings). Throws config_error
/// ("container.wall") on a negative or non-finite wall.
shape container(const vec3& lo, const vec3& hi, real wall, bool open_top = true);
/// Explicit points, m. Throws config_error ("<name>.points[i]") on a non-finite point.
shape points(std::vector<vec3> pts, std::string name = "points");

/// Lattice sampling: points lo + (i + 1/2) * spacing inside the shape, each moved by a uniform random
/// offset of up to jitter * spacing per axis (jitter in [0, 0.49]), reproducible from `seed`. Throws config_error
/// for a spacing that is not finite and > 0 or a jitter outside [0, 0.49], and naming the shape when its bounds
/// are not finite or its lattice would hold more than max_points points.
std::vector<vec3> sample(const shape& s, real spacing, real jitter = 0, std::uint32_t seed = 1);

}  // namespace shapes

PAINTSPH_NAMESPACE_END
