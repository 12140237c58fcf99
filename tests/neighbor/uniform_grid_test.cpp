#include <catch2/catch.hpp>

#include <algorithm>
#include <limits>
#include <random>

#include <tbb/global_control.h>

#include "paintsph/core/error.hpp"
#include "paintsph/neighbor/uniform_grid.hpp"

namespace ps = paintsph;
using ps::real;
using ps::neighbor::neighbor_lists;
using ps::neighbor::uniform_grid;

namespace {
std::vector<std::vector<std::uint32_t>> brute_force(std::span<const ps::vec3> pts, std::span<const ps::vec3> queries, real r, bool exclude_self) {
  std::vector<std::vector<std::uint32_t>> out(queries.size());
  for (std::size_t i = 0; i < queries.size(); ++i) {
    if (!ps::all_finite(queries[i])) continue;
    for (std::size_t j = 0; j < pts.size(); ++j) {
      if (exclude_self && i == j) continue;
      if (ps::all_finite(pts[j]) && (pts[j] - queries[i]).squaredNorm() < r * r) out[i].push_back(static_cast<std::uint32_t>(j));
    }
  }
  return out;
}

void check_same(const neighbor_lists& lists, const std::vector<std::vector<std::uint32_t>>& expect) {
  REQUIRE(lists.queries() == expect.size());
  for (std::size_t i = 0; i < expect.size(); ++i) {
    auto got = std::vector<std::uint32_t>(lists.of(i).begin(), lists.of(i).end());
    std::sort(got.begin(), got.end());
    INFO("query " << i);
    REQUIRE(got == expect[i]);
  }
}

const ps::aabb unit_box{ps::vec3::Zero(), ps::vec3::Ones()};

std::vector<ps::vec3> random_points(std::size_t n, unsigned seed, real lo = 0, real hi = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<real> u(lo, hi);
  std::vector<ps::vec3> p(n);
  for (auto& x : p) x = ps::vec3(u(rng), u(rng), u(rng));
  return p;
}
}  // namespace

TEST_CASE("uniform grid matches brute force on random points", "[uniform_grid]") {
  const auto pts = random_points(3000, 1);
  uniform_grid g;
  const auto st = g.index(pts, real(0.07), unit_box);
  CHECK(st.outside == 0);
  CHECK(st.non_finite == 0);
  neighbor_lists l;
  g.build_self_lists(l);
  check_same(l, brute_force(pts, pts, real(0.07), true));
}

TEST_CASE("uniform grid matches brute force on clustered points", "[uniform_grid]") {
  std::mt19937 rng(7);
  std::normal_distribution<real> n(0, real(0.02));
  std::vector<ps::vec3> pts;
  for (int c = 0; c < 5; ++c) {
    const ps::vec3 centre(real(0.2) + real(0.15) * real(c), real(0.5), real(0.3) + real(0.1) * real(c));
    for (int i = 0; i < 400; ++i) pts.push_back(centre + ps::vec3(n(rng), n(rng), n(rng)));
  }
  uniform_grid g;
  g.index(pts, real(0.03), unit_box);
  neighbor_lists l;
  g.build_self_lists(l);
  check_same(l, brute_force(pts, pts, real(0.03), true));
}

TEST_CASE("uniform grid matches brute force on a lattice with points on cell borders", "[uniform_grid]") {
  // Spacing equal to half the cell size puts every other point exactly on a cell border, and pairs at
  // exactly the radius are excluded (the test is r < h).
  std::vector<ps::vec3> pts;
  const real h = real(0.125);
  for (int z = 0; z <= 8; ++z)
    for (int y = 0; y <= 8; ++y)
      for (int x = 0; x <= 8; ++x) pts.emplace_back(real(x) * h / 2, real(y) * h / 2, real(z) * h / 2);
  uniform_grid g;
  g.index(pts, h, ps::aabb{ps::vec3::Zero(), ps::vec3::Constant(real(0.5))});
  neighbor_lists l;
  g.build_self_lists(l);
  check_same(l, brute_force(pts, pts, h, true));
}

TEST_CASE("uniform grid keeps points outside the domain and finds their neighbours", "[uniform_grid]") {
  auto pts = random_points(1500, 3, real(-0.3), real(1.3));
  uniform_grid g;
  const auto st = g.index(pts, real(0.1), unit_box);
  CHECK(st.outside > 0);
  neighbor_lists l;
  g.build_self_lists(l);
  check_same(l, brute_force(pts, pts, real(0.1), true));
}

TEST_CASE("uniform grid flags non-finite points and gives them no neighbours", "[uniform_grid]") {
  auto pts = random_points(500, 4);
  pts[10].x() = std::numeric_limits<real>::quiet_NaN();
  pts[20].y() = std::numeric_limits<real>::infinity();
  uniform_grid g;
  const auto st = g.index(pts, real(0.1), unit_box);
  CHECK(st.non_finite == 2);
  neighbor_lists l;
  g.build_self_lists(l);
  CHECK(l.of(10).empty());
  CHECK(l.of(20).empty());
  check_same(l, brute_force(pts, pts, real(0.1), true));
}

TEST_CASE("uniform grid answers queries for arbitrary points", "[uniform_grid]") {
  const auto pts = random_points(2000, 5);
  const auto queries = random_points(300, 6, real(-0.1), real(1.1));
  uniform_grid g;
  g.index(pts, real(0.08), unit_box);
  neighbor_lists l;
  g.build_query_lists(queries, l);
  const auto expect = brute_force(pts, queries, real(0.08), false);
  check_same(l, expect);
  for (std::size_t i = 0; i < queries.size(); ++i) {
    std::vector<std::uint32_t> got;
    g.for_each_near(queries[i], real(0.08), [&](std::uint32_t j) { got.push_back(j); });
    std::sort(got.begin(), got.end());
    REQUIRE(got == expect[i]);
  }
}

TEST_CASE("uniform grid rejects bad settings with a clear error", "[uniform_grid]") {
  uniform_grid g;
  const std::vector<ps::vec3> pts{ps::vec3::Zero()};
  CHECK_THROWS_AS(g.index(pts, real(0), unit_box), ps::config_error);
  CHECK_THROWS_AS(g.index(pts, std::numeric_limits<real>::quiet_NaN(), unit_box), ps::config_error);
  CHECK_THROWS_AS(g.index(pts, real(0.1), ps::aabb{ps::vec3::Ones(), ps::vec3::Zero()}), ps::config_error);
  CHECK_THROWS_WITH(g.index(pts, real(1e-5), ps::aabb{ps::vec3::Zero(), ps::vec3::Constant(100)}), Catch::Contains("uniform_grid.domain"));
}

TEST_CASE("uniform grid is bitwise identical with 1 and 2 threads", "[uniform_grid][determinism]") {
  const auto pts = random_points(20000, 9);
  auto run = [&](int threads) {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    uniform_grid g;
    g.index(pts, real(0.05), unit_box);
    neighbor_lists l;
    g.build_self_lists(l);
    return std::make_pair(std::vector<std::uint32_t>(g.cell_order().begin(), g.cell_order().end()), l);
  };
  const auto a = run(1), b = run(2);
  CHECK(a.first == b.first);
  CHECK(a.second.offsets == b.second.offsets);
  CHECK(a.second.indices == b.second.indices);
}
