#include "paintsph/render/mesh.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

PAINTSPH_NAMESPACE_BEGIN

namespace render {

edge_report check_edges(const triangle_mesh& mesh) {
  edge_report r;
  struct half {
    std::uint64_t key;  // (min, max) vertex pair
    bool forward;       // traversed min -> max
  };
  std::vector<half> h;
  h.reserve(mesh.triangles.size() * 3);
  const std::size_t nv = mesh.positions.size();
  for (const auto& t : mesh.triangles) {
    if (t[0] >= nv || t[1] >= nv || t[2] >= nv || t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      ++r.bad_indices;
      continue;
    }
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = t[static_cast<std::size_t>(e)], b = t[static_cast<std::size_t>((e + 1) % 3)];
      const std::uint64_t lo = std::min(a, b), hi = std::max(a, b);
      h.push_back({(lo << 32) | hi, a < b});
    }
  }
  std::sort(h.begin(), h.end(), [](const half& x, const half& y) { return x.key < y.key || (x.key == y.key && x.forward < y.forward); });
  for (std::size_t i = 0; i < h.size();) {
    std::size_t j = i;
    while (j < h.size() && h[j].key == h[i].key) ++j;
    ++r.edges;
    const std::size_t n = j - i;
    if (n == 1) ++r.boundary;
    if (n > 2) ++r.non_manifold;
    if (n == 2 && h[i].forward == h[i + 1].forward) ++r.misoriented;
    i = j;
  }
  return r;
}

void compute_face_average_normals(triangle_mesh& mesh) {
  std::vector<vec3> n(mesh.positions.size(), vec3::Zero());
  for (const auto& t : mesh.triangles) {
    const vec3& a = mesh.positions[t[0]];
    const vec3 f = (mesh.positions[t[1]] - a).cross(mesh.positions[t[2]] - a);  // length = 2 * area
    for (auto v : t) n[v] += f;
  }
  for (auto& v : n) {
    const real len = v.norm();
    v = len > real(0) ? vec3(v / len) : vec3::Zero();
  }
  mesh.normals = std::move(n);
}

double enclosed_volume(const triangle_mesh& mesh) noexcept {
  double v = 0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.positions[t[0]].cast<double>(), b = mesh.positions[t[1]].cast<double>(),
                          c = mesh.positions[t[2]].cast<double>();
    v += a.dot(b.cross(c));
  }
  return v / 6.0;
}

}  // namespace render

PAINTSPH_NAMESPACE_END
