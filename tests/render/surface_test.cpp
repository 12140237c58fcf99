#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

#include <tbb/global_control.h>

#include "paintsph/core/error.hpp"
#include "paintsph/render/surface.hpp"

namespace ps = paintsph;
namespace rd = ps::render;
using ps::real;

namespace {
// Lattice points of spacing s inside a ball of radius R around c.
std::vector<ps::vec3> lattice_ball(real s, real R, const ps::vec3& c = ps::vec3::Zero(), real jitter = 0, unsigned seed = 1) {
  std::vector<ps::vec3> pts;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<real> u(-jitter, jitter);
  const int n = static_cast<int>(std::ceil(R / s)) + 1;
  for (int k = -n; k <= n; ++k)
    for (int j = -n; j <= n; ++j)
      for (int i = -n; i <= n; ++i) {
        const ps::vec3 p = s * ps::vec3(real(i), real(j), real(k));
        if (p.norm() <= R) pts.push_back(c + p + s * ps::vec3(u(rng), u(rng), u(rng)));
      }
  return pts;
}

rd::surface_settings settings_for(real s) {
  rd::surface_settings st;
  st.cell_size = real(0.5) * s;
  st.kernel_radius = 2 * s;
  st.particle_radius = real(0.5) * s;
  return st;
}
}  // namespace

TEST_CASE("surface of a lattice sphere lies at its volume-equivalent radius and is watertight", "[render][surface]") {
  const real s = real(0.01);
  for (real R : {real(6) * s, real(10) * s}) {
    const auto pts = lattice_ball(s, R);
    // Volume-equivalent radius: each lattice particle stands for a cube s^3 of liquid.
    const double r_eq = static_cast<double>(s) * std::cbrt(3.0 * static_cast<double>(pts.size()) / (4.0 * std::numbers::pi));
    const auto mesh = rd::extract_surface({pts, {}, {}}, settings_for(s));
    REQUIRE(!mesh.empty());
    double mean = 0, lo = 1e30, hi = 0, outward = 0;
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      const double r = static_cast<double>(mesh.positions[v].norm());
      mean += r;
      lo = std::min(lo, r);
      hi = std::max(hi, r);
      outward += static_cast<double>(mesh.normals[v].dot(mesh.positions[v].normalized()));
    }
    mean /= static_cast<double>(mesh.vertex_count());
    outward /= static_cast<double>(mesh.vertex_count());
    const auto e = rd::check_edges(mesh);
    const double vol = rd::enclosed_volume(mesh), vol_eq = 4.0 / 3.0 * std::numbers::pi * r_eq * r_eq * r_eq;
    INFO("R = " << R << " m, N = " << pts.size() << ", r_eq = " << r_eq << " m; mean vertex radius " << mean << " (min " << lo << ", max "
                << hi << "), (mean - r_eq)/s = " << (mean - r_eq) / static_cast<double>(s) << ", (mean - R)/s = "
                << (mean - static_cast<double>(R)) / static_cast<double>(s) << "; volume / volume_eq = " << vol / vol_eq << "; "
                << mesh.vertex_count() << " vertices, " << mesh.triangle_count() << " triangles; mean normal . radial = " << outward);
    WARN("sphere R = " << R / s << " s: (mean vertex radius - r_eq) / s = " << (mean - r_eq) / static_cast<double>(s) << ", (mean - R)/s = "
                       << (mean - static_cast<double>(R)) / static_cast<double>(s) << ", volume ratio " << vol / vol_eq);
    CHECK(std::abs(mean - r_eq) < 0.5 * static_cast<double>(s));
    CHECK(hi - lo < 1.0 * static_cast<double>(s));
    CHECK(e.watertight());
    CHECK(e.boundary == 0);
    CHECK(e.non_manifold == 0);
    CHECK(e.misoriented == 0);
    CHECK(vol > 0);
    CHECK(std::abs(vol / vol_eq - 1.0) < 0.15);
    CHECK(outward > 0.95);
    // Euler characteristic of a sphere: V - E + F = 2.
    CHECK(static_cast<long>(mesh.vertex_count()) - static_cast<long>(e.edges) + static_cast<long>(mesh.triangle_count()) == 2);
  }
}

TEST_CASE("surface of jittered blobs, a thin sheet and lone particles is watertight", "[render][surface]") {
  const real s = real(0.01);
  std::vector<ps::vec3> pts = lattice_ball(s, 5 * s, ps::vec3::Zero(), real(0.35), 3);
  const auto b2 = lattice_ball(s, 3 * s, ps::vec3(real(0.11), 0, 0), real(0.35), 4);  // close to the first: may merge
  pts.insert(pts.end(), b2.begin(), b2.end());
  for (int i = 0; i < 20; ++i)  // a one-particle-thick sheet
    for (int k = 0; k < 20; ++k) pts.push_back(ps::vec3(real(-0.1) + s * real(i), real(-0.12), real(-0.1) + s * real(k)));
  pts.push_back(ps::vec3(real(0.2), real(0.2), real(0.2)));  // a lone droplet
  pts.push_back(ps::vec3(real(0.2), real(0.2) + s, real(0.2)));
  for (real r : {real(0.5) * s, real(0.8) * s}) {
    auto st = settings_for(s);
    st.particle_radius = r;
    const auto mesh = rd::extract_surface({pts, {}, {}}, st);
    const auto e = rd::check_edges(mesh);
    INFO("particle radius " << r << ": " << mesh.triangle_count() << " triangles, boundary " << e.boundary << ", non-manifold "
                            << e.non_manifold << ", misoriented " << e.misoriented);
    CHECK(mesh.triangle_count() > 1000);
    CHECK(e.watertight());
    for (const auto& n : mesh.normals) CHECK(ps::all_finite(n));
  }
}

TEST_CASE("surface leaves skipped (absorbed) particles out and is identical for any thread count", "[render][surface][threads]") {
  const real s = real(0.01);
  auto pts = lattice_ball(s, 4 * s, ps::vec3::Zero(), real(0.2), 5);
  const std::size_t first = pts.size();
  const auto b2 = lattice_ball(s, 4 * s, ps::vec3(real(0.2), 0, 0), real(0.2), 6);
  pts.insert(pts.end(), b2.begin(), b2.end());
  std::vector<std::uint8_t> skip(pts.size(), 0);
  for (std::size_t i = first; i < pts.size(); ++i) skip[i] = 1;
  const auto st = settings_for(s);
  const auto both = rd::extract_surface({pts, {}, {}}, st);
  const auto one = rd::extract_surface({pts, skip, {}}, st);
  const auto alone = rd::extract_surface({std::span<const ps::vec3>(pts).first(first), {}, {}}, st);
  CHECK(one.triangle_count() < both.triangle_count() * 6 / 10);
  for (const auto& p : one.positions) CHECK(p.x() < real(0.1));
  CHECK(one.triangle_count() == alone.triangle_count());

  std::vector<ps::vec3> ref_pos;
  std::vector<std::array<std::uint32_t, 3>> ref_tri;
  for (int threads : {1, 2, 4}) {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    const auto m = rd::extract_surface({pts, {}, {}}, st);
    if (ref_pos.empty()) {
      ref_pos = m.positions;
      ref_tri = m.triangles;
    } else {
      INFO("threads = " << threads);
      CHECK(m.positions == ref_pos);
      CHECK(m.triangles == ref_tri);
    }
  }
}

TEST_CASE("surface field is evaluated only in the narrow band and marching tetrahedra meshes an analytic sphere", "[render][surface]") {
  const real s = real(0.01);
  const std::vector<ps::vec3> one{ps::vec3::Zero()};
  const auto st = settings_for(s);
  const auto phi = rd::zhu_bridson_field({one, {}, {}}, st);
  std::size_t band = 0;
  for (int k = 0; k < phi.dims().z(); ++k)
    for (int j = 0; j < phi.dims().y(); ++j)
      for (int i = 0; i < phi.dims().x(); ++i) {
        const real d = phi.node_position(i, j, k).norm();
        if (d < real(0.999) * st.kernel_radius) {
          ++band;
          CHECK(phi.at(i, j, k) == Approx(d - st.particle_radius).margin(1e-6));  // one particle: phi = |x - x_i| - r
        } else if (d > real(1.001) * st.kernel_radius) {
          CHECK(phi.at(i, j, k) == st.kernel_radius);
        }
      }
  CHECK(band > 100);

  // An analytic signed distance to a sphere of radius 0.3 on a 41^3 grid.
  ps::splat::grid3 g(ps::splat::grid_spec{ps::vec3::Constant(real(-0.5)), real(0.025), ps::ivec3(41, 41, 41)}, 1);
  for (int k = 0; k < 41; ++k)
    for (int j = 0; j < 41; ++j)
      for (int i = 0; i < 41; ++i) g.at(i, j, k) = g.node_position(i, j, k).norm() - real(0.3);
  const auto m = rd::marching_tetrahedra(g);
  double worst = 0, worst_n = 0;
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    worst = std::max(worst, std::abs(static_cast<double>(m.positions[v].norm()) - 0.3));
    worst_n = std::max(worst_n, 1.0 - static_cast<double>(m.normals[v].dot(m.positions[v].normalized())));
  }
  INFO("analytic sphere: max radius error " << worst << " m, max 1 - n.r " << worst_n);
  CHECK(worst < 0.003);
  CHECK(worst_n < 0.02);
  CHECK(rd::check_edges(m).watertight());
}

TEST_CASE("surface rejects bad input with a config_error naming the field", "[render][surface]") {
  const std::vector<ps::vec3> pts{ps::vec3::Zero(), ps::vec3::UnitX()};
  auto st = settings_for(real(0.01));
  auto field_of = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const ps::config_error& e) {
      return e.field();
    }
    return "no error";
  };
  auto bad = st;
  bad.cell_size = std::numeric_limits<real>::quiet_NaN();
  CHECK(field_of([&] { (void)rd::extract_surface({pts, {}, {}}, bad); }) == "surface_settings.cell_size");
  bad = st;
  bad.kernel_radius = st.particle_radius;
  CHECK(field_of([&] { (void)rd::extract_surface({pts, {}, {}}, bad); }) == "surface_settings.kernel_radius");
  const std::vector<std::uint8_t> skip(3, 0);
  CHECK(field_of([&] { (void)rd::extract_surface({pts, skip, {}}, st); }) == "surface_source.skip.size()");
  const std::vector<std::uint8_t> all(2, 1);
  CHECK(field_of([&] { (void)rd::extract_surface({pts, all, {}}, st); }) == "surface_source.positions");
  bad = st;
  bad.max_nodes = 1000;
  CHECK(field_of([&] { (void)rd::extract_surface({pts, {}, {}}, bad); }) == "surface_settings.cell_size");
}
