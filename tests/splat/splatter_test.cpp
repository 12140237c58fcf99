#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include <tbb/global_control.h>

#include "paintsph/core/error.hpp"
#include "paintsph/core/kernels.hpp"
#include "paintsph/splat/splatter.hpp"

namespace ps = paintsph;
namespace sp = ps::splat;
using ps::real;

namespace {
// A cubic lattice block of n^3 particles of spacing s starting at the origin, rest density rho0.
ps::particle_set lattice(int n, real s, real rho0, std::size_t pigments = 0, real jitter = 0) {
  ps::particle_set set(pigments);
  std::mt19937 rng(7);
  std::uniform_real_distribution<real> u(-jitter, jitter);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const ps::vec3 p = s * ps::vec3(real(i), real(j), real(k)) + ps::vec3(u(rng), u(rng), u(rng)) * s;
        set.add(p, rho0 * s * s * s, 0);
      }
  for (auto& d : set.densities()) d = rho0;
  return set;
}

// Direct sum over every particle, in double, for one node.
std::vector<double> brute_node(const ps::particle_set& set, std::span<const real> field, std::size_t comps, const ps::vec3& x, real h,
                               bool shepard, const std::vector<std::uint8_t>* skip = nullptr) {
  ps::kernels::cubic_spline k(h);
  std::vector<double> acc(comps, 0.0);
  double w = 0;
  for (std::size_t j = 0; j < set.size(); ++j) {
    if (skip != nullptr && (*skip)[j] != 0) continue;
    const double v = static_cast<double>(set.masses()[j]) / static_cast<double>(set.densities()[j]);
    const double wj = v * static_cast<double>(k.value((x - set.positions()[j]).norm()));
    w += wj;
    for (std::size_t c = 0; c < comps; ++c) acc[c] += wj * static_cast<double>(field[j * comps + c]);
  }
  if (shepard)
    for (auto& a : acc) a = w >= 1e-3 ? a / w : 0.0;
  return acc;
}
}  // namespace

TEST_CASE("splatter Shepard reproduces a constant field and raw density reads rho0 inside a lattice", "[splat]") {
  const real s = real(0.01), rho0 = real(1000);
  auto set = lattice(16, s, rho0, 2);
  for (std::size_t i = 0; i < set.size(); ++i) {
    set.concentration(i)[0] = real(0.25);
    set.concentration(i)[1] = real(0.75);
  }
  sp::splat_settings st;
  st.support = 2 * s;
  const auto spec = sp::grid_spec::covering({ps::vec3::Constant(-2 * s), ps::vec3::Constant(17 * s)}, real(0.4) * s);
  const auto src = sp::particle_source::of(set);
  const sp::grid3 c = sp::splat_to_grid(src, sp::field_view::multi(set.concentrations(), 2), spec, st);
  REQUIRE(c.components() == 2);
  REQUIRE(c.values().size() == c.node_count() * 2);
  double worst = 0;
  int filled = 0, empty_far = 0;
  for (int k = 0; k < c.dims().z(); ++k)
    for (int j = 0; j < c.dims().y(); ++j)
      for (int i = 0; i < c.dims().x(); ++i) {
        const ps::vec3 x = c.node_position(i, j, k);
        const bool inside = (x.array() >= real(2) * s).all() && (x.array() <= real(13) * s).all();
        const bool far = (x.array() < real(-1.05) * s).any();
        if (inside) {
          worst = std::max(worst, std::abs(static_cast<double>(c.at(i, j, k, 0)) - 0.25));
          worst = std::max(worst, std::abs(static_cast<double>(c.at(i, j, k, 1)) - 0.75));
          ++filled;
        }
        if (far && c.at(i, j, k, 0) == real(0)) ++empty_far;
      }
  INFO("max Shepard error on a constant field = " << worst << " over " << filled << " nodes");
  CHECK(filled > 1000);
  CHECK(worst < 1e-5);
  CHECK(empty_far > 0);

  st.mode = sp::normalization::raw;
  const sp::grid3 rho = sp::splat_to_grid(src, sp::field_view::scalar(set.densities()), spec, st);
  double max_rel = 0;
  for (int k = 0; k < rho.dims().z(); ++k)
    for (int j = 0; j < rho.dims().y(); ++j)
      for (int i = 0; i < rho.dims().x(); ++i) {
        const ps::vec3 x = rho.node_position(i, j, k);
        if ((x.array() >= real(3) * s).all() && (x.array() <= real(12) * s).all())
          max_rel = std::max(max_rel, std::abs(static_cast<double>(rho.at(i, j, k)) / 1000.0 - 1.0));
      }
  INFO("max relative error of the raw SPH density inside = " << max_rel);
  CHECK(max_rel < 0.02);
}

TEST_CASE("splatter matches a direct sum over all particles on jittered particles", "[splat]") {
  const real s = real(0.02);
  auto set = lattice(10, s, real(1000), 3, real(0.3));
  std::mt19937 rng(3);
  std::uniform_real_distribution<real> u(0, 1);
  for (auto& c : set.concentrations()) c = u(rng);
  for (auto& d : set.densities()) d = real(900) + real(200) * u(rng);
  std::vector<std::uint8_t> skip(set.size(), 0);
  for (std::size_t i = 0; i < skip.size(); i += 7) skip[i] = 1;

  sp::splat_settings st;
  st.support = real(2.1) * s;
  auto src = sp::particle_source::of(set);
  src.skip = skip;
  const auto spec = sp::grid_spec::covering({ps::vec3::Constant(-3 * s), ps::vec3::Constant(12 * s)}, real(0.7) * s);
  for (auto mode : {sp::normalization::shepard, sp::normalization::raw}) {
    st.mode = mode;
    const sp::grid3 g = sp::splat_to_grid(src, sp::field_view::multi(set.concentrations(), 3), spec, st);
    double worst = 0, scale = 0;
    for (int k = 0; k < g.dims().z(); k += 2)
      for (int j = 0; j < g.dims().y(); j += 3)
        for (int i = 0; i < g.dims().x(); ++i) {
          const auto e =
              brute_node(set, set.concentrations(), 3, g.node_position(i, j, k), st.support, mode == sp::normalization::shepard, &skip);
          for (std::size_t c = 0; c < 3; ++c) {
            worst = std::max(worst, std::abs(e[c] - static_cast<double>(g.at(i, j, k, c))));
            scale = std::max(scale, std::abs(e[c]));
          }
        }
    INFO("mode " << static_cast<int>(mode) << ": max |grid - direct| = " << worst << " (largest value " << scale << ")");
    CHECK(scale > 0.1);
    CHECK(worst < 2e-5 * scale + 1e-6);
  }
}

TEST_CASE("splatter output is bitwise identical for any thread count", "[splat][threads]") {
  const real s = real(0.01);
  auto set = lattice(24, s, real(1000), 1, real(0.4));
  std::mt19937 rng(5);
  std::uniform_real_distribution<real> u(0, 1);
  for (auto& c : set.concentrations()) c = u(rng);
  for (auto& v : set.velocities()) v = ps::vec3(u(rng), u(rng), u(rng));
  sp::splat_settings st;
  st.support = 2 * s;
  const auto spec = sp::grid_spec::covering({ps::vec3::Constant(-s), ps::vec3::Constant(25 * s)}, real(0.5) * s);
  const auto src = sp::particle_source::of(set);
  std::vector<real> first;
  for (int threads : {1, 2, 3}) {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    const auto g = sp::splat_to_grid(src, sp::field_view::vectors(set.velocities()), spec, st);
    std::vector<real> now(g.values().begin(), g.values().end());
    if (first.empty()) {
      first = now;
    } else {
      INFO("threads = " << threads);
      CHECK(now == first);
    }
  }
}

TEST_CASE("splatter onto a plane gives column amounts (raw) and concentrations (Shepard)", "[splat]") {
  // A slab of 20 x 20 x 4 particles lying on the paper plane y = 0, concentration 0.5.
  const real s = real(0.001), rho0 = real(1000);
  ps::particle_set set(1);
  for (int k = 0; k < 20; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 20; ++i) {
        const auto idx = set.add(s * ps::vec3(real(i) + real(0.5), real(j) + real(0.5), real(k) + real(0.5)), rho0 * s * s * s, 0);
        set.concentration(idx)[0] = real(0.5);
        set.densities()[idx] = rho0;
      }
  sp::plane_spec ps_;
  ps_.origin = ps::vec3::Zero();
  ps_.u_axis = ps::vec3::UnitX();
  ps_.v_axis = ps::vec3::UnitZ();
  ps_.spacing = real(0.5) * s;
  ps_.dims = {41, 41};
  sp::splat_settings st;
  st.support = 2 * s;
  st.mode = sp::normalization::raw;
  const auto src = sp::particle_source::of(set);
  const sp::map2 raw = sp::splat_to_plane(src, sp::field_view::multi(set.concentrations(), 1), ps_, st);
  REQUIRE(raw.width() == 41);
  // Interior: column of 4 particles, thickness 4 s, concentration 0.5 -> 2 s of pigment per area.
  const double expect = 0.5 * 4 * static_cast<double>(s);
  double worst = 0;
  for (int iv = 10; iv <= 30; ++iv)
    for (int iu = 10; iu <= 30; ++iu) worst = std::max(worst, std::abs(static_cast<double>(raw.at(iu, iv)) / expect - 1.0));
  INFO("raw plane splat relative error inside = " << worst);
  CHECK(worst < 0.02);

  st.mode = sp::normalization::shepard;
  st.plane_distance = real(1.1) * s;  // only the bottom layer (y = 0.5 s) counts
  const sp::map2 she = sp::splat_to_plane(src, sp::field_view::multi(set.concentrations(), 1), ps_, st);
  CHECK(she.at(20, 20) == Approx(0.5).epsilon(1e-5));
  st.mode = sp::normalization::raw;
  const sp::map2 bottom = sp::splat_to_plane(src, sp::field_view::multi(set.concentrations(), 1), ps_, st);
  CHECK(static_cast<double>(bottom.at(20, 20)) == Approx(0.5 * static_cast<double>(s)).epsilon(0.02));
}

TEST_CASE("splatter leaves skipped particles out exactly as if they were removed", "[splat]") {
  const real s = real(0.01);
  auto set = lattice(8, s, real(1000), 1, real(0.3));
  for (std::size_t i = 0; i < set.size(); ++i) set.concentration(i)[0] = real(i % 5) * real(0.2);
  std::vector<std::uint8_t> skip(set.size(), 0);
  for (std::size_t i = 0; i < set.size(); i += 3) skip[i] = 1;
  sp::splat_settings st;
  st.support = 2 * s;
  const auto spec = sp::grid_spec::covering({ps::vec3::Constant(-s), ps::vec3::Constant(9 * s)}, real(0.5) * s);
  auto src = sp::particle_source::of(set);
  src.skip = skip;
  const auto a = sp::splat_to_grid(src, sp::field_view::scalar(set.concentrations()), spec, st);
  auto removed = set;
  removed.remove_if(skip);
  const auto b = sp::splat_to_grid(sp::particle_source::of(removed), sp::field_view::scalar(removed.concentrations()), spec, st);
  REQUIRE(a.values().size() == b.values().size());
  CHECK(std::equal(a.values().begin(), a.values().end(), b.values().begin()));
}

TEST_CASE("splatter rejects bad input with a config_error naming the field", "[splat]") {
  auto set = lattice(3, real(0.01), real(1000), 1);
  sp::splat_settings st;
  st.support = real(0.02);
  const auto src = sp::particle_source::of(set);
  const auto field = sp::field_view::scalar(set.concentrations());
  auto field_of = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const ps::config_error& e) {
      return e.field();
    }
    return "no error";
  };
  sp::grid_spec spec{ps::vec3::Zero(), real(0.01), ps::ivec3(0, 4, 4)};
  CHECK(field_of([&] { (void)sp::splat_to_grid(src, field, spec, st); }) == "grid_spec.dims");
  spec.dims = ps::ivec3(4, 4, 4);
  spec.spacing = std::numeric_limits<real>::quiet_NaN();
  CHECK(field_of([&] { (void)sp::splat_to_grid(src, field, spec, st); }) == "grid_spec.spacing");
  spec.spacing = real(0.01);
  auto bad = src;
  bad.masses = bad.masses.subspan(1);
  CHECK(field_of([&] { (void)sp::splat_to_grid(bad, field, spec, st); }) == "particle_source.masses.size()");
  CHECK(field_of([&] {
          (void)sp::splat_to_grid(src, sp::field_view{field.values.subspan(2), 1}, spec, st);
        }) == "field_view.values.size()");
  std::vector<std::uint8_t> skip(2, 0);
  bad = src;
  bad.skip = skip;
  CHECK(field_of([&] { (void)sp::splat_to_grid(bad, field, spec, st); }) == "particle_source.skip.size()");
  auto st2 = st;
  st2.support = real(-1);
  CHECK(field_of([&] { (void)sp::splat_to_grid(src, field, spec, st2); }) == "splat_settings.support");
  auto zero_density = set;
  zero_density.densities()[4] = 0;
  CHECK_THROWS_AS(sp::splat_to_grid(sp::particle_source::of(zero_density), field, spec, st), ps::config_error);
  auto uniform = sp::particle_source{set.positions(), {}, {}, real(1e-6), {}};
  CHECK_NOTHROW(sp::splat_to_grid(uniform, field, spec, st));
  sp::plane_spec pl;
  pl.spacing = real(0.01);
  pl.dims = {4, 4};
  pl.v_axis = ps::vec3::UnitX();
  CHECK(field_of([&] { (void)sp::splat_to_plane(src, field, pl, st); }) == "plane_spec.v_axis");
  try {
    spec.dims = ps::ivec3(4, -2, 4);
    (void)sp::splat_to_grid(src, field, spec, st);
  } catch (const ps::config_error& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.find("(4, -2, 4)") != std::string::npos);
    CHECK(what.find("at least 1") != std::string::npos);
  }
}
