// Periodic neighbour search (neighbor/uniform_grid.hpp, neighbor/periodic.hpp): the lists on a grid with periodic
// axes equal a brute-force minimum-image search, every pair once; a grid without periodic axes is unchanged.
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>
#include <vector>

#include "paintsph/core/error.hpp"
#include "paintsph/neighbor/periodic.hpp"
#include "paintsph/neighbor/uniform_grid.hpp"

namespace ps = paintsph;
using ps::real;
using ps::vec3;
using ps::neighbor::neighbor_lists;
using ps::neighbor::periodic_axes;
using ps::neighbor::periodic_box;
using ps::neighbor::uniform_grid;

namespace {

// Brute force: j is a neighbour of query i when the minimum-image distance is below r.
std::vector<std::vector<std::uint32_t>> brute_force(const std::vector<vec3>& pts, const std::vector<vec3>& queries, real r,
                                                    bool exclude_self, const periodic_box& box) {
  std::vector<std::vector<std::uint32_t>> out(queries.size());
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const vec3 q = box.wrap(queries[i]);
    for (std::size_t j = 0; j < pts.size(); ++j) {
      if (exclude_self && i == j) continue;
      if (box.separation(q, box.wrap(pts[j])).squaredNorm() < r * r) out[i].push_back(static_cast<std::uint32_t>(j));
    }
  }
  return out;
}

// Lists must equal the brute force exactly (no pair missing, none twice) except for pairs within a rounding of the
// radius, which either side may count.
void check_same(const neighbor_lists& lists, const std::vector<std::vector<std::uint32_t>>& expect, const std::vector<vec3>& pts,
                const std::vector<vec3>& queries, real r, const periodic_box& box, std::size_t& pairs) {
  REQUIRE(lists.queries() == expect.size());
  for (std::size_t i = 0; i < expect.size(); ++i) {
    auto got = std::vector<std::uint32_t>(lists.of(i).begin(), lists.of(i).end());
    std::sort(got.begin(), got.end());
    INFO("query " << i);
    REQUIRE(std::adjacent_find(got.begin(), got.end()) == got.end());  // no pair twice
    std::vector<std::uint32_t> diff;
    std::set_symmetric_difference(got.begin(), got.end(), expect[i].begin(), expect[i].end(), std::back_inserter(diff));
    for (const std::uint32_t j : diff) {
      const real d = box.separation(box.wrap(queries[i]), box.wrap(pts[j])).norm();
      INFO("neighbour " << j << " at " << d << " m");
      CHECK(std::abs(d - r) < real(1e-5) * r);
    }
    pairs += got.size();
  }
}

std::vector<vec3> random_points(std::size_t n, unsigned seed, const vec3& lo, const vec3& hi) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<real> u(0, 1);
  std::vector<vec3> p(n);
  for (auto& x : p) x = lo + vec3(u(rng), u(rng), u(rng)).cwiseProduct(hi - lo);
  return p;
}

}  // namespace

TEST_CASE("periodic grid lists equal a brute-force minimum-image search", "[periodic][uniform_grid]") {
  // A box whose extents are not multiples of the radius (cells of extent / floor(extent / r) >= r on periodic
  // axes), every combination of periodic axes, points slightly outside the box on some axes.
  const ps::aabb box{vec3(-0.1f, 0.2f, 0.0f), vec3(0.55f, 0.71f, 0.33f)};
  const real r = real(0.1);
  const auto pts = random_points(2500, 7, box.lo - vec3::Constant(0.02f), box.hi + vec3::Constant(0.02f));
  const auto queries = random_points(700, 8, box.lo - vec3::Constant(0.05f), box.hi + vec3::Constant(0.05f));
  for (int mask = 0; mask < 8; ++mask) {
    const periodic_axes axes{(mask & 1) != 0, (mask & 2) != 0, (mask & 4) != 0};
    const periodic_box pb = periodic_box::make(box, axes);
    INFO("periodic axes mask " << mask);
    uniform_grid g;
    g.index(pts, r, box, axes);
    for (int a = 0; a < 3; ++a) {
      if (!axes[static_cast<std::size_t>(a)]) continue;
      CHECK(static_cast<real>(g.dims()[a]) * r <= box.hi[a] - box.lo[a] + real(1e-6));  // cells >= r
    }
    neighbor_lists self, query;
    g.build_self_lists(self);
    std::size_t self_pairs = 0, query_pairs = 0;
    check_same(self, brute_force(pts, pts, r, true, pb), pts, pts, r, pb, self_pairs);
    g.build_query_lists(queries, query);
    check_same(query, brute_force(pts, queries, r, false, pb), pts, queries, r, pb, query_pairs);
    // for_each_near visits the same set.
    for (std::size_t i = 0; i < queries.size(); i += 7) {
      std::vector<std::uint32_t> got;
      g.for_each_near(queries[i], r, [&](std::uint32_t j) { got.push_back(j); });
      std::sort(got.begin(), got.end());
      auto lst = std::vector<std::uint32_t>(query.of(i).begin(), query.of(i).end());
      std::sort(lst.begin(), lst.end());
      CHECK(got == lst);
    }
    // More periodic axes -> more pairs (the faces now have neighbours); a check that the wrap is not a no-op.
    if (mask == 0) CHECK(self_pairs > 0);
    if (mask == 7) {
      // Fully periodic: the density of pairs is uniform, about n^2 (4/3 pi r^3) / V ordered pairs for the points
      // inside (the 2% outside the box on each side are wrapped in).
      const double vol = static_cast<double>((box.hi - box.lo).prod());
      const double expect = 2500.0 * 2499.0 * (4.0 / 3.0 * 3.14159265 * 1e-3) / (vol * 1.0);
      CHECK(static_cast<double>(self_pairs) > 0.8 * expect);
    }
  }
}

TEST_CASE("periodic grid finds a pair across a periodic face once at its nearest image", "[periodic][uniform_grid]") {
  // Three cells on the axis (the smallest allowed), points near both faces.
  const ps::aabb box{vec3(0, 0, 0), vec3(0.3f, 1, 1)};
  const std::vector<vec3> pts{vec3(0.01f, 0.5f, 0.5f), vec3(0.29f, 0.5f, 0.5f), vec3(0.15f, 0.5f, 0.5f)};
  uniform_grid g;
  g.index(pts, real(0.1), box, periodic_axes{true, false, false});
  REQUIRE(g.dims().x() == 3);
  neighbor_lists l;
  g.build_self_lists(l);
  REQUIRE(l.of(0).size() == 1);
  CHECK(l.of(0)[0] == 1);
  REQUIRE(l.of(1).size() == 1);
  CHECK(l.of(1)[0] == 0);
  CHECK(l.of(2).empty());
  const periodic_box pb = g.periodic();
  CHECK(pb.separation(pts[0], pts[1]).x() == Approx(0.02).margin(1e-6));
  CHECK(pb.separation(pts[1], pts[0]).x() == Approx(-0.02).margin(1e-6));
}

TEST_CASE("periodic grid axis shorter than 3 radii is a config_error", "[periodic][uniform_grid]") {
  const ps::aabb box{vec3(0, 0, 0), vec3(0.25f, 1, 1)};
  const std::vector<vec3> pts{vec3(0.1f, 0.5f, 0.5f)};
  uniform_grid g;
  CHECK_THROWS_AS(g.index(pts, real(0.1), box, periodic_axes{true, false, false}), ps::config_error);
  CHECK_NOTHROW(g.index(pts, real(0.1), box, periodic_axes{false, true, true}));
}

TEST_CASE("grid without periodic axes is unchanged by the periodic code path", "[periodic][uniform_grid]") {
  const ps::aabb box{vec3(0, 0, 0), vec3(1, 0.7f, 0.4f)};
  const auto pts = random_points(4000, 3, box.lo - vec3::Constant(0.05f), box.hi + vec3::Constant(0.05f));
  uniform_grid a, b;
  a.index(pts, real(0.07), box);
  b.index(pts, real(0.07), box, periodic_axes{});
  neighbor_lists la, lb;
  a.build_self_lists(la);
  b.build_self_lists(lb);
  CHECK(la.offsets == lb.offsets);
  CHECK(la.indices == lb.indices);
  CHECK(std::equal(a.cell_order().begin(), a.cell_order().end(), b.cell_order().begin(), b.cell_order().end()));
  CHECK_FALSE(b.periodic().any);
  CHECK(b.periodic().separation(pts[0], pts[1]) == vec3(pts[0] - pts[1]));
}
