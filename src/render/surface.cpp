#include "paintsph/render/surface.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <vector>

#include "paintsph/core/parallel.hpp"

#include <Eigen/Geometry>

#include "../splat/block_bins.hpp"
#include "paintsph/core/error.hpp"
#include "paintsph/core/validate.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace render {

namespace {

// ---- marching-tetrahedra tables -------------------------------------------------------------------
// Cube corners are coded c = x + 2y + 4z. An edge of the Kuhn triangulation joins corners u and v with
// u a bit-subset of v; its direction code is v ^ u in 1..7 (1 x, 2 y, 3 xy, 4 z, 5 xz, 6 yz, 7 xyz) and
// it is stored at the node of corner u.
struct tet_edge {
  std::uint8_t a, b;  // tet vertex slots
};
struct tet_tri {
  tet_edge e[3];
};
struct tables {
  int tet[6][4];          // corner codes of each tetrahedron's vertices
  tet_tri tri[6][16][2];  // triangles for each inside mask of the 4 vertices
  int count[6][16];

  tables() {
    const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (int t = 0; t < 6; ++t) {
      const int a = 1 << perms[t][0], b = 1 << perms[t][1];
      tet[t][0] = 0;
      tet[t][1] = a;
      tet[t][2] = a | b;
      tet[t][3] = 7;
    }
    auto corner = [](int c) { return Eigen::Vector3d(c & 1, (c >> 1) & 1, (c >> 2) & 1); };
    for (int t = 0; t < 6; ++t)
      for (int m = 0; m < 16; ++m) {
        std::vector<std::uint8_t> in, out;
        for (std::uint8_t s = 0; s < 4; ++s) ((m >> s) & 1 ? in : out).push_back(s);
        std::vector<std::array<tet_edge, 3>> tris;
        if (in.size() == 1) tris.push_back({tet_edge{in[0], out[0]}, tet_edge{in[0], out[1]}, tet_edge{in[0], out[2]}});
        if (in.size() == 3) tris.push_back({tet_edge{out[0], in[0]}, tet_edge{out[0], in[1]}, tet_edge{out[0], in[2]}});
        if (in.size() == 2) {
          const tet_edge q[4] = {{in[0], out[0]}, {in[0], out[1]}, {in[1], out[1]}, {in[1], out[0]}};
          tris.push_back({q[0], q[1], q[2]});
          tris.push_back({q[0], q[2], q[3]});
        }
        Eigen::Vector3d ci = Eigen::Vector3d::Zero(), co = Eigen::Vector3d::Zero();
        for (auto s : in) ci += corner(tet[t][s]) / static_cast<double>(in.size());
        for (auto s : out) co += corner(tet[t][s]) / static_cast<double>(out.size());
        count[t][m] = static_cast<int>(tris.size());
        for (std::size_t k = 0; k < tris.size(); ++k) {
          auto mid = [&](const tet_edge& e) -> Eigen::Vector3d { return 0.5 * (corner(tet[t][e.a]) + corner(tet[t][e.b])); };
          const Eigen::Vector3d n = (mid(tris[k][1]) - mid(tris[k][0])).cross(mid(tris[k][2]) - mid(tris[k][0]));
          if (n.dot(co - ci) < 0) std::swap(tris[k][1], tris[k][2]);  // wind so the normal points inside -> outside
          for (int e = 0; e < 3; ++e) tri[t][m][k].e[e] = tris[k][static_cast<std::size_t>(e)];
        }
      }
  }
};

const tables& mt_tables() {
  static const tables t;
  return t;
}

// One row of nodes of one particle: the kernel weight k = max(0, 1 - r^2/R^2)^3 and its moments. A free
// function over restrict pointers so that it vectorises.
void zb_row(real* __restrict w0, real* __restrict w1, real* __restrict w2, real* __restrict w3, real* __restrict w4, int count, real x0,
            real dx, real ryz, real inv_R2, const vec3& q, real r) {
  const real qx = q.x(), qy = q.y(), qz = q.z();
  for (int c = 0; c < count; ++c) {  // int: int -> float converts in SIMD, 64-bit unsigned does not
    const real dxi = x0 - static_cast<real>(c) * dx;
    const real u = real(1) - (dxi * dxi + ryz) * inv_R2;
    const real t = real(0.5) * (u + std::abs(u));  // max(u, 0) without a branch, so the loop vectorises
    const real w = t * t * t;
    w0[c] += w;
    w1[c] += w * qx;
    w2[c] += w * qy;
    w3[c] += w * qz;
    w4[c] += w * r;
  }
}

}  // namespace

void surface_settings::validate() const {
  validate::positive("surface_settings.cell_size", cell_size);
  validate::positive("surface_settings.particle_radius", particle_radius);
  validate::positive("surface_settings.kernel_radius", kernel_radius);
  if (!(kernel_radius > particle_radius))
    throw config_error("surface_settings.kernel_radius", fmt::format("{}", kernel_radius),
                       fmt::format("a value > particle_radius = {} m (about 4 particle radii)", particle_radius));
  if (max_nodes < 8) throw config_error("surface_settings.max_nodes", fmt::format("{}", max_nodes), "at least 8");
}

splat::grid3 zhu_bridson_field(const surface_source& p, const surface_settings& s) {
  s.validate();
  const std::size_t n = p.positions.size();
  if (n >= std::size_t{0xffffffffu})
    throw config_error("surface_source.positions.size()", fmt::format("{}", n), "fewer than 2^32 - 1 particles");
  if (!p.skip.empty() && p.skip.size() != n)
    throw config_error("surface_source.skip.size()", fmt::format("{}", p.skip.size()), fmt::format("0 or positions.size() = {}", n));
  if (!p.radii.empty() && p.radii.size() != n)
    throw config_error("surface_source.radii.size()", fmt::format("{}", p.radii.size()), fmt::format("0 or positions.size() = {}", n));

  aabb box{vec3::Constant(std::numeric_limits<real>::max()), vec3::Constant(std::numeric_limits<real>::lowest())};
  std::size_t used = 0;
  real rmax = s.particle_radius;
  for (std::size_t i = 0; i < n; ++i) {
    if ((!p.skip.empty() && p.skip[i] != 0) || !all_finite(p.positions[i])) continue;
    if (!p.radii.empty()) {
      if (!(std::isfinite(p.radii[i]) && p.radii[i] > real(0)))
        throw config_error(fmt::format("surface_source.radii[{}]", i), fmt::format("{}", p.radii[i]), "a finite radius > 0 m");
      rmax = std::max(rmax, p.radii[i]);
    }
    box.lo = box.lo.cwiseMin(p.positions[i]);
    box.hi = box.hi.cwiseMax(p.positions[i]);
    ++used;
  }
  if (used == 0) throw config_error("surface_source.positions", "no usable particle", "at least one finite, non-skipped position");
  const real R = s.kernel_radius, dx = s.cell_size;
  if (!(rmax < R)) throw config_error("surface_source.radii (largest)", fmt::format("{}", rmax), fmt::format("< kernel_radius = {} m", R));
  const splat::grid_spec spec = splat::grid_spec::covering(box.inflated(R + 2 * dx), dx);
  if (spec.node_count() > s.max_nodes)
    throw config_error("surface_settings.cell_size",
                       fmt::format("{} (a {} x {} x {} grid)", dx, spec.dims.x(), spec.dims.y(), spec.dims.z()),
                       fmt::format("a cell size giving at most max_nodes = {} nodes", s.max_nodes));
  splat::grid3 phi(spec, 1);

  std::vector<vec3> local(n);
  const real nan = std::numeric_limits<real>::quiet_NaN();
  for (std::size_t i = 0; i < n; ++i) {
    const bool use = (p.skip.empty() || p.skip[i] == 0) && all_finite(p.positions[i]);
    local[i] = use ? vec3(p.positions[i] - spec.origin) : vec3::Constant(nan);
  }
  splat::detail::block_bins bins;
  // Large blocks: a particle's support (about 2 R / dx nodes across) is then rarely split between blocks,
  // which would cut its rows into shorter pieces (32 instead of 8 nodes made this pass 1.5x faster).
  const int block = std::max(32, static_cast<int>(std::ceil(2 * R / dx)));
  bins.build(local, spec.dims, dx, R, block);
  const real R2 = R * R, inv_R2 = real(1) / R2;
  const auto nx = static_cast<std::size_t>(spec.dims.x()), ny = static_cast<std::size_t>(spec.dims.y());
  std::span<real> out = phi.values();
  splat::detail::for_each_block(bins, [&](const ivec3& b) {
    const ivec3 lo = bins.block_lo(b), hi = bins.block_hi(b), ext = hi - lo;
    const std::size_t m = static_cast<std::size_t>(ext.x()) * static_cast<std::size_t>(ext.y()) * static_cast<std::size_t>(ext.z());
    auto lidx = [&](int i, int j, int k) {
      return (static_cast<std::size_t>(k - lo.z()) * static_cast<std::size_t>(ext.y()) + static_cast<std::size_t>(j - lo.y())) *
                 static_cast<std::size_t>(ext.x()) +
             static_cast<std::size_t>(i - lo.x());
    };
    // Five block-local arrays (structure of arrays so the row loop vectorises): w, w x, w y, w z, w r.
    std::vector<real> acc(bins.block_empty(b) ? 0 : 5 * m, real(0));
    if (!acc.empty()) {
      bins.for_each_candidate(b, [&](std::uint32_t pj, const vec3& q, const ivec3& nlo, const ivec3& nhi) {
        const real r = p.radii.empty() ? s.particle_radius : p.radii[pj];
        for (int k = nlo.z(); k <= nhi.z(); ++k) {
          const real dz = q.z() - static_cast<real>(k) * dx;
          for (int j = nlo.y(); j <= nhi.y(); ++j) {
            const real dy = q.y() - static_cast<real>(j) * dx;
            const real ryz = dy * dy + dz * dz;
            if (ryz >= R2) continue;
            // The whole clipped box row: the weight is exactly 0 outside R, and trimming each row to the exact
            // run (a sqrt and two roundings per row) measured slower.
            const int i0 = nlo.x(), i1 = nhi.x();
            if (i1 < i0) continue;
            const std::size_t first = lidx(i0, j, k);
            real* __restrict w0 = acc.data() + first;
            real* __restrict w1 = w0 + m;
            real* __restrict w2 = w1 + m;
            real* __restrict w3 = w2 + m;
            real* __restrict w4 = w3 + m;
            zb_row(w0, w1, w2, w3, w4, i1 - i0 + 1, q.x() - static_cast<real>(i0) * dx, dx, ryz, inv_R2, q, r);
          }
        }
      });
    }
    for (int k = lo.z(); k < hi.z(); ++k)
      for (int j = lo.y(); j < hi.y(); ++j)
        for (int i = lo.x(); i < hi.x(); ++i) {
          real& o = out[(static_cast<std::size_t>(k) * ny + static_cast<std::size_t>(j)) * nx + static_cast<std::size_t>(i)];
          const std::size_t l = lidx(i, j, k);
          if (acc.empty() || !(acc[l] > real(0))) {
            o = R;  // outside the narrow band
            continue;
          }
          const real inv = real(1) / acc[l];
          const vec3 xbar(acc[m + l] * inv, acc[2 * m + l] * inv, acc[3 * m + l] * inv);
          const vec3 x(static_cast<real>(i) * dx, static_cast<real>(j) * dx, static_cast<real>(k) * dx);
          o = (x - xbar).norm() - acc[4 * m + l] * inv;
        }
  });
  return phi;
}

triangle_mesh marching_tetrahedra(const splat::grid3& phi, real iso) {
  if (phi.components() != 1)
    throw config_error("marching_tetrahedra phi.components()", fmt::format("{}", phi.components()), "1 value per node");
  if (!std::isfinite(iso)) throw config_error("marching_tetrahedra iso", fmt::format("{}", iso), "a finite value");
  triangle_mesh mesh;
  const ivec3 d = phi.dims();
  if (d.x() < 2 || d.y() < 2 || d.z() < 2) return mesh;
  const auto nx = static_cast<std::size_t>(d.x()), ny = static_cast<std::size_t>(d.y()), nz = static_cast<std::size_t>(d.z());
  const std::span<const real> f = phi.values();
  auto node = [&](std::size_t i, std::size_t j, std::size_t k) { return (k * ny + j) * nx + i; };
  auto inside = [&](std::size_t v) { return f[v] < iso; };

  // Pass 1: which of the 7 edges leaving each node cross the surface; vertices counted per z slice.
  std::vector<std::uint8_t> mask(nx * ny * nz, 0);
  std::vector<std::uint32_t> first(nx * ny * nz, 0);
  std::vector<std::size_t> slice_count(nz + 1, 0);
  parallel_for_ranges(nz, 1, [&](std::size_t r_begin, std::size_t r_end) {
    for (std::size_t k = r_begin; k != r_end; ++k) {
      std::size_t c = 0;
      for (std::size_t j = 0; j < ny; ++j)
        for (std::size_t i = 0; i < nx; ++i) {
          const std::size_t v = node(i, j, k);
          const bool a = inside(v);
          std::uint8_t m = 0;
          for (int code = 1; code < 8; ++code) {
            const std::size_t oi = i + static_cast<std::size_t>(code & 1), oj = j + static_cast<std::size_t>((code >> 1) & 1),
                              ok = k + static_cast<std::size_t>((code >> 2) & 1);
            if (oi >= nx || oj >= ny || ok >= nz) continue;
            if (inside(node(oi, oj, ok)) != a) m = static_cast<std::uint8_t>(m | (1u << (code - 1)));
          }
          mask[v] = m;
          c += static_cast<std::size_t>(std::popcount(m));
        }
      slice_count[k + 1] = c;
    }
  });
  for (std::size_t k = 0; k < nz; ++k) slice_count[k + 1] += slice_count[k];
  if (slice_count[nz] >= std::size_t{0xffffffffu})
    throw config_error("marching_tetrahedra vertices", fmt::format("{}", slice_count[nz]), "fewer than 2^32 - 1 (coarsen the grid)");
  mesh.positions.resize(slice_count[nz]);

  // Pass 2: vertex positions by linear interpolation of phi along each crossing edge.
  const real h = phi.spacing();
  const vec3 o = phi.origin();
  parallel_for_ranges(nz, 1, [&](std::size_t r_begin, std::size_t r_end) {
    for (std::size_t k = r_begin; k != r_end; ++k) {
      std::size_t next = slice_count[k];
      for (std::size_t j = 0; j < ny; ++j)
        for (std::size_t i = 0; i < nx; ++i) {
          const std::size_t v = node(i, j, k);
          first[v] = static_cast<std::uint32_t>(next);
          const std::uint8_t m = mask[v];
          if (m == 0) continue;
          const vec3 xa = o + h * vec3(static_cast<real>(i), static_cast<real>(j), static_cast<real>(k));
          for (int code = 1; code < 8; ++code) {
            if (((m >> (code - 1)) & 1) == 0) continue;
            const vec3 off(static_cast<real>(code & 1), static_cast<real>((code >> 1) & 1), static_cast<real>((code >> 2) & 1));
            const std::size_t w = node(i + static_cast<std::size_t>(code & 1), j + static_cast<std::size_t>((code >> 1) & 1),
                                       k + static_cast<std::size_t>((code >> 2) & 1));
            const real fa = f[v] - iso, fb = f[w] - iso;  // opposite sides, so fa != fb
            const real t = std::clamp(fa / (fa - fb), real(0), real(1));
            mesh.positions[next++] = xa + (t * h) * off;
          }
        }
    }
  });

  // Pass 3: triangles, cell slab by cell slab, concatenated in slab order.
  const tables& tb = mt_tables();
  auto vertex = [&](std::size_t ci, std::size_t cj, std::size_t ck, int cu, int cv) {
    const int lo = (cu & cv) == cu ? cu : cv;
    const int code = cu ^ cv;
    const std::size_t v = node(ci + static_cast<std::size_t>(lo & 1), cj + static_cast<std::size_t>((lo >> 1) & 1),
                               ck + static_cast<std::size_t>((lo >> 2) & 1));
    return first[v] + static_cast<std::uint32_t>(std::popcount(static_cast<unsigned>(mask[v]) & ((1u << (code - 1)) - 1u)));
  };
  std::vector<std::vector<std::array<std::uint32_t, 3>>> slabs(nz - 1);
  parallel_for_ranges(nz - 1, 1, [&](std::size_t r_begin, std::size_t r_end) {
    for (std::size_t k = r_begin; k != r_end; ++k) {
      auto& tris = slabs[k];
      for (std::size_t j = 0; j + 1 < ny; ++j)
        for (std::size_t i = 0; i + 1 < nx; ++i) {
          int cube = 0;
          for (int c = 0; c < 8; ++c)
            if (inside(node(i + static_cast<std::size_t>(c & 1), j + static_cast<std::size_t>((c >> 1) & 1),
                            k + static_cast<std::size_t>((c >> 2) & 1))))
              cube |= 1 << c;
          if (cube == 0 || cube == 255) continue;
          for (int t = 0; t < 6; ++t) {
            int m = 0;
            for (int s = 0; s < 4; ++s)
              if ((cube >> tb.tet[t][s]) & 1) m |= 1 << s;
            for (int q = 0; q < tb.count[t][m]; ++q) {
              const tet_tri& tr = tb.tri[t][m][q];
              std::array<std::uint32_t, 3> tri{};
              for (int e = 0; e < 3; ++e) tri[static_cast<std::size_t>(e)] = vertex(i, j, k, tb.tet[t][tr.e[e].a], tb.tet[t][tr.e[e].b]);
              tris.push_back(tri);
            }
          }
        }
    }
  });
  std::size_t total = 0;
  for (const auto& sl : slabs) total += sl.size();
  mesh.triangles.reserve(total);
  for (const auto& sl : slabs) mesh.triangles.insert(mesh.triangles.end(), sl.begin(), sl.end());
  compute_face_average_normals(mesh);

  // A vertex whose triangles are all degenerate (phi exactly iso at a node puts several vertices on it) gets
  // no face normal; give it the normalised central-difference gradient of phi at the nearer edge end.
  if (std::none_of(mesh.normals.begin(), mesh.normals.end(), [](const vec3& n) { return n.isZero(); })) return mesh;
  auto grad = [&](std::size_t i, std::size_t j, std::size_t k) {
    auto diff = [&](std::size_t lo_, std::size_t hi_, real span) { return (f[hi_] - f[lo_]) / span; };
    const std::size_t im = i > 0 ? i - 1 : i, ip = i + 1 < nx ? i + 1 : i;
    const std::size_t jm = j > 0 ? j - 1 : j, jp = j + 1 < ny ? j + 1 : j;
    const std::size_t km = k > 0 ? k - 1 : k, kp = k + 1 < nz ? k + 1 : k;
    return vec3(diff(node(im, j, k), node(ip, j, k), static_cast<real>(ip - im) * h),
                diff(node(i, jm, k), node(i, jp, k), static_cast<real>(jp - jm) * h),
                diff(node(i, j, km), node(i, j, kp), static_cast<real>(kp - km) * h));
  };
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        const std::size_t v = node(i, j, k);
        for (int code = 1, slot = 0; code < 8; ++code) {
          if (((mask[v] >> (code - 1)) & 1) == 0) continue;
          const std::size_t id = first[v] + static_cast<std::size_t>(slot++);
          if (!mesh.normals[id].isZero()) continue;
          const std::size_t oi = i + static_cast<std::size_t>(code & 1), oj = j + static_cast<std::size_t>((code >> 1) & 1),
                            ok = k + static_cast<std::size_t>((code >> 2) & 1);
          const bool near_a = std::abs(f[v] - iso) <= std::abs(f[node(oi, oj, ok)] - iso);
          const vec3 g = near_a ? grad(i, j, k) : grad(oi, oj, ok);
          const real len = g.norm();
          if (len > real(0)) mesh.normals[id] = g / len;
        }
      }
  return mesh;
}

triangle_mesh extract_surface(const surface_source& particles, const surface_settings& settings) {
  return marching_tetrahedra(zhu_bridson_field(particles, settings), 0);
}

}  // namespace render

PAINTSPH_NAMESPACE_END
