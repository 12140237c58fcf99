#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <limits>
#include <numeric>
#include <random>

#include <tbb/global_control.h>

#include "paintsph/core/error.hpp"
#include "paintsph/core/kernels.hpp"
#include "paintsph/core/parallel.hpp"
#include "paintsph/core/particle_set.hpp"
#include "paintsph/neighbor/uniform_grid.hpp"

namespace ps = paintsph;
using ps::real;
using ps::neighbor::neighbor_lists;
using ps::neighbor::uniform_grid;

namespace {
std::vector<std::vector<std::uint32_t>> brute_force(std::span<const ps::vec3> pts, std::span<const ps::vec3> queries, real r,
                                                    bool exclude_self) {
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

TEST_CASE("uniform grid is bitwise identical with 1 and 2 threads", "[uniform_grid][determinism][threads]") {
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

namespace {
std::uint32_t cell_key(const uniform_grid& g, const ps::vec3& p) {
  const ps::ivec3 c = g.cell_of(p);
  return static_cast<std::uint32_t>((c.z() * g.dims().y() + c.y()) * g.dims().x() + c.x());
}

// rho_i = sum_j m W(|x_i - x_j|) over the CSR lists, self included, in the fixed-block gather form.
std::vector<real> density(std::span<const ps::vec3> x, const neighbor_lists& l, real h) {
  const ps::kernels::cubic_spline w(h);
  std::vector<real> rho(x.size());
  ps::parallel_for_each(x.size(), [&](std::size_t i) {
    real s = w.value(0);
    for (const std::uint32_t j : l.of(i)) s += w.value((x[i] - x[j]).norm());
    rho[i] = s;
  });
  return rho;
}
}  // namespace

TEST_CASE("uniform grid cell order is the stable sort by cell, also across counting-sort chunks", "[uniform_grid]") {
  // 200k points make the counting sort cut the input into several chunks with their own histograms.
  auto pts = random_points(200000, 11, real(-0.05), real(1.05));
  pts[5].z() = std::numeric_limits<real>::quiet_NaN();
  uniform_grid g;
  const auto st = g.index(pts, real(0.05), unit_box);
  CHECK(st.non_finite == 1);
  std::vector<std::uint32_t> expect(pts.size());
  std::iota(expect.begin(), expect.end(), 0u);
  const auto invalid = static_cast<std::uint32_t>(g.cell_count());
  auto key = [&](std::uint32_t i) { return ps::all_finite(pts[i]) ? cell_key(g, pts[i]) : invalid; };
  std::stable_sort(expect.begin(), expect.end(), [&](std::uint32_t a, std::uint32_t b) { return key(a) < key(b); });
  const std::vector<std::uint32_t> got(g.cell_order().begin(), g.cell_order().end());
  REQUIRE(got == expect);
  CHECK(got.back() == 5u);
  for (std::size_t c = 0; c < g.cell_count(); ++c)
    for (std::uint32_t k = g.cell_starts()[c]; k < g.cell_starts()[c + 1]; ++k) REQUIRE(key(got[k]) == c);
}

TEST_CASE("uniform grid query lists match brute force on cell borders, outside the domain and for non-finite queries", "[uniform_grid]") {
  std::vector<ps::vec3> pts;
  const real h = real(0.125);
  for (int z = -2; z <= 10; ++z)
    for (int y = -2; y <= 10; ++y)
      for (int x = -2; x <= 10; ++x) pts.emplace_back(real(x) * h / 2, real(y) * h / 2, real(z) * h / 2);
  auto queries = pts;  // exactly on the points, so on cell borders too
  const auto extra = random_points(500, 12, real(-0.3), real(0.8));
  queries.insert(queries.end(), extra.begin(), extra.end());
  queries.emplace_back(std::numeric_limits<real>::quiet_NaN(), real(0), real(0));
  queries.emplace_back(real(0), -std::numeric_limits<real>::infinity(), real(0));
  uniform_grid g;
  const auto st = g.index(pts, h, ps::aabb{ps::vec3::Zero(), ps::vec3::Constant(real(0.5))});
  CHECK(st.outside > 0);
  neighbor_lists l;
  g.build_query_lists(queries, l);
  check_same(l, brute_force(pts, queries, h, false));
  CHECK(l.of(queries.size() - 1).empty());
  CHECK(l.of(queries.size() - 2).empty());
}

TEST_CASE("uniform grid handles a domain far from the origin, a sparse grid and empty input", "[uniform_grid]") {
  SECTION("far from the origin: self is still excluded") {
    auto pts = random_points(2000, 13, real(1000), real(1001));
    uniform_grid g;
    g.index(pts, real(0.09), ps::aabb{ps::vec3::Constant(1000), ps::vec3::Constant(1001)});
    neighbor_lists l;
    g.build_self_lists(l);
    check_same(l, brute_force(pts, pts, real(0.09), true));
  }
  SECTION("many more cells than points") {
    const auto pts = random_points(300, 14, real(0), real(100));
    uniform_grid g;
    g.index(pts, real(0.5), ps::aabb{ps::vec3::Zero(), ps::vec3::Constant(100)});
    neighbor_lists l;
    g.build_self_lists(l);
    check_same(l, brute_force(pts, pts, real(0.5), true));
  }
  SECTION("no points") {
    uniform_grid g;
    g.index(std::span<const ps::vec3>{}, real(0.1), unit_box);
    neighbor_lists l;
    g.build_self_lists(l);
    CHECK(l.queries() == 0);
    const auto q = random_points(10, 15);
    g.build_query_lists(q, l);
    CHECK(l.queries() == 10);
    CHECK(l.pairs() == 0);
    CHECK(g.morton_order().empty());
  }
}

TEST_CASE("uniform grid Morton order visits cells along the Z curve and reorders a particle set", "[uniform_grid][reorder]") {
  auto pts = random_points(5000, 16, real(-0.1), real(1.1));
  pts[7].x() = std::numeric_limits<real>::infinity();
  ps::particle_set set(2);
  for (const auto& p : pts) set.add(p, real(1), 0);
  for (std::size_t i = 0; i < set.size(); ++i) set.concentration(i)[1] = static_cast<real>(i);
  uniform_grid g;
  g.index(set.positions(), real(0.1), unit_box);
  const auto order = g.morton_order();

  // A permutation; cells in increasing Morton code of their coordinates; input order inside a cell.
  std::vector<std::uint32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t k = 0; k < sorted.size(); ++k) REQUIRE(sorted[k] == k);
  CHECK(order.back() == 7u);
  auto morton = [](const ps::ivec3& c) {
    std::uint64_t m = 0;
    for (int b = 0; b < 8; ++b)
      for (int a = 0; a < 3; ++a) m |= static_cast<std::uint64_t>((c[a] >> b) & 1) << (3 * b + a);
    return m;
  };
  for (std::size_t k = 1; k + 1 < order.size(); ++k) {
    const auto ma = morton(g.cell_of(pts[order[k - 1]])), mb = morton(g.cell_of(pts[order[k]]));
    REQUIRE(ma <= mb);
    if (ma == mb) REQUIRE(order[k - 1] < order[k]);
  }

  // Reorder every field, tell the grid, and the lists are those of a fresh index of the new positions.
  set.reorder(order);
  g.renumber(order);
  for (std::size_t k = 0; k < set.size(); ++k) {
    REQUIRE(set.ids()[k] == order[k]);
    REQUIRE(set.concentration(k)[1] == static_cast<real>(order[k]));
    if (ps::all_finite(pts[order[k]])) REQUIRE(set.positions()[k] == pts[order[k]]);
  }
  neighbor_lists renumbered, fresh;
  g.build_self_lists(renumbered);
  uniform_grid g2;
  g2.index(set.positions(), real(0.1), unit_box);
  g2.build_self_lists(fresh);
  CHECK(renumbered.offsets == fresh.offsets);
  CHECK(renumbered.indices == fresh.indices);
  check_same(renumbered, brute_force(set.positions(), set.positions(), real(0.1), true));
}

TEST_CASE("uniform grid cell-order reorder plus renumber equals indexing again", "[uniform_grid][reorder]") {
  const auto pts = random_points(8000, 17);
  ps::particle_set set;
  for (const auto& p : pts) set.add(p, real(1), 0);
  uniform_grid g;
  g.index(set.positions(), real(0.06), unit_box);
  set.reorder(g.cell_order());
  g.renumber(g.cell_order());  // may alias the grid's own storage
  for (std::size_t k = 0; k < g.size(); ++k) REQUIRE(g.cell_order()[k] == k);
  neighbor_lists a, b;
  g.build_self_lists(a);
  uniform_grid g2;
  g2.index(set.positions(), real(0.06), unit_box);
  g2.build_self_lists(b);
  CHECK(a.offsets == b.offsets);
  CHECK(a.indices == b.indices);
}

TEST_CASE("uniform grid and a cubic-spline density over it are bitwise identical with 1 and 2 threads",
          "[uniform_grid][determinism][threads]") {
  // Large enough for several counting-sort chunks and many list chunks; clustered so chunks are uneven.
  auto pts = random_points(150000, 18);
  std::mt19937 rng(19);
  std::normal_distribution<real> nd(0, real(0.08));
  for (int i = 0; i < 20000; ++i) pts.emplace_back(real(0.5) + nd(rng), real(0.5) + nd(rng), real(0.5) + nd(rng));
  const real h = real(0.025);
  struct result {
    std::vector<std::uint32_t> cell_order, morton;
    neighbor_lists self, query;
    std::vector<real> rho;
  };
  auto run = [&](int threads) {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    result r;
    uniform_grid g;
    g.index(pts, h, unit_box);
    r.cell_order.assign(g.cell_order().begin(), g.cell_order().end());
    r.morton = g.morton_order();
    g.build_self_lists(r.self);
    g.build_query_lists(std::span<const ps::vec3>(pts).first(20000), r.query);
    r.rho = density(pts, r.self, h);
    return r;
  };
  const auto a = run(1), b = run(2);
  CHECK(a.cell_order == b.cell_order);
  CHECK(a.morton == b.morton);
  CHECK(a.self.offsets == b.self.offsets);
  CHECK(a.self.indices == b.self.indices);
  CHECK(a.query.offsets == b.query.offsets);
  CHECK(a.query.indices == b.query.indices);
  REQUIRE(a.rho.size() == b.rho.size());
  CHECK(std::memcmp(a.rho.data(), b.rho.data(), a.rho.size() * sizeof(real)) == 0);
  INFO("mean neighbours " << static_cast<double>(a.self.pairs()) / static_cast<double>(pts.size()));
  CHECK(a.self.pairs() > 10 * pts.size());
}
