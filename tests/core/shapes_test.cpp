// Lattice sampling of shapes: containers keep their walls a fixed distance from the fluid at any spacing.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include <paintsph/core/shapes.hpp>

namespace ps = paintsph;
using ps::real;
using ps::vec3;

TEST_CASE("container walls sit on their own lattice at any spacing", "[shapes]") {
  // Inner sizes that are not whole numbers of spacings: a lattice centred in the outer bounds used to put
  // the inner wall layer anywhere within 0.5 s of the inner face (0.07 s from a fluid particle at worst).
  const vec3 lo(0, 0, 0), hi(real(0.1), real(0.07), real(0.05));
  for (const real s : {real(0.0043088694), real(0.0047), real(0.005)}) {
    const auto wall = ps::shapes::sample(ps::shapes::container(lo, hi, 3 * s), s);
    const auto fluid = ps::shapes::sample(ps::shapes::box(lo, hi), s);
    REQUIRE(!wall.empty());
    REQUIRE(!fluid.empty());
    // Every wall particle is (k + 1/2) s outside the inner box along the axes where it is outside.
    double worst_layer = 0;
    for (const vec3& p : wall) {
      for (int a = 0; a < 3; ++a) {
        const double below = static_cast<double>(lo[a] - p[a]), above = static_cast<double>(p[a] - hi[a]);
        for (const double d : {below, above}) {
          if (d <= 0) continue;
          const double layer = d / static_cast<double>(s) - 0.5;
          worst_layer = std::max(worst_layer, std::abs(layer - std::round(layer)));
        }
      }
    }
    CHECK(worst_layer < 1e-4);
    // No wall particle inside the interior, and none above an open top.
    for (const vec3& p : wall) {
      const bool interior = p.x() > lo.x() && p.x() < hi.x() && p.z() > lo.z() && p.z() < hi.z() && p.y() > lo.y();
      CHECK_FALSE(interior);
      CHECK(p.y() <= hi.y());
    }
    // The nearest wall particle to any fluid particle of a box filling the interior is at least s away
    // and at most 1.5 s (the box lattice is centred in its extent).
    double nearest = std::numeric_limits<double>::max(), farthest_first = 0;
    for (const vec3& f : fluid) {
      double d2 = std::numeric_limits<double>::max();
      for (const vec3& w : wall) d2 = std::min(d2, static_cast<double>((f - w).squaredNorm()));
      nearest = std::min(nearest, std::sqrt(d2));
      if (f.y() < lo.y() + s) farthest_first = std::max(farthest_first, std::sqrt(d2));
    }
    fmt::print("container at s = {:.7f} m: {} wall particles, nearest wall to fluid {:.3f} s, bottom layer at most {:.3f} s\n", s,
               wall.size(), nearest / static_cast<double>(s), farthest_first / static_cast<double>(s));
    CHECK(nearest >= 0.9999 * static_cast<double>(s));
    CHECK(farthest_first <= 1.5001 * static_cast<double>(s));
  }
}

TEST_CASE("a closed container also walls the top and a union keeps the container's lattice", "[shapes]") {
  const real s = real(0.01);
  const vec3 lo(0, 0, 0), hi(real(0.105), real(0.05), real(0.05));
  const auto closed = ps::shapes::sample(ps::shapes::container(lo, hi, s, false), s);
  const auto open = ps::shapes::sample(ps::shapes::container(lo, hi, s, true), s);
  std::size_t above = 0;
  for (const vec3& p : closed) above += p.y() > hi.y() ? 1 : 0;
  // 1 layer, interior 10 x 5 x 5 cells plus a wall column on each side: the lid is 12 x 7 particles.
  CHECK(above == 12 * 7);
  CHECK(closed.size() == open.size() + above);
  const auto u = ps::shapes::sample(
      ps::shapes::union_of({ps::shapes::container(lo, hi, s, true), ps::shapes::box(vec3(real(0.3), 0, 0), vec3(real(0.32), s, s))}), s);
  CHECK(u.size() == open.size() + 2);
}
