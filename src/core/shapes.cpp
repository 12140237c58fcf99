#include "paintsph/core/shapes.hpp"

#include <cmath>
#include <random>

PAINTSPH_NAMESPACE_BEGIN

namespace shapes {

shape box(const vec3& lo, const vec3& hi) {
  return {"box", aabb{lo, hi}, [lo, hi](const vec3& p) { return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all(); }, {}};
}

shape sphere(const vec3& centre, real radius) {
  return {"sphere",
          aabb{centre - vec3::Constant(radius), centre + vec3::Constant(radius)},
          [centre, radius](const vec3& p) { return (p - centre).squaredNorm() <= radius * radius; },
          {}};
}

shape cylinder(const vec3& base_centre, real radius, real height) {
  return {"cylinder",
          aabb{base_centre - vec3(radius, 0, radius), base_centre + vec3(radius, height, radius)},
          [base_centre, radius, height](const vec3& p) {
            const vec3 d = p - base_centre;
            return d.y() >= 0 && d.y() <= height && d.x() * d.x() + d.z() * d.z() <= radius * radius;
          },
          {}};
}

shape union_of(std::vector<shape> parts) {
  shape u;
  u.name = "union";
  if (parts.empty()) return u;
  u.bounds = parts.front().bounds;
  std::vector<shape> analytic;
  for (auto& p : parts) {
    u.bounds = u.bounds.merged(p.bounds);
    u.points.insert(u.points.end(), p.points.begin(), p.points.end());
    if (p.inside && p.points.empty()) analytic.push_back(std::move(p));
  }
  if (!analytic.empty()) {
    u.inside = [analytic](const vec3& p) {
      for (const auto& s : analytic)
        if (s.inside(p)) return true;
      return false;
    };
  }
  return u;
}

shape container(const vec3& lo, const vec3& hi, real wall, bool open_top) {
  const vec3 olo = lo - vec3::Constant(wall);
  vec3 ohi = hi + vec3::Constant(wall);
  if (open_top) ohi.y() = hi.y();
  return {"container",
          aabb{olo, ohi},
          [lo, hi, olo, ohi, open_top](const vec3& p) {
            const bool in_outer = (p.array() >= olo.array()).all() && (p.array() <= ohi.array()).all();
            const bool in_inner =
                p.x() > lo.x() && p.x() < hi.x() && p.z() > lo.z() && p.z() < hi.z() && p.y() > lo.y() && (open_top || p.y() < hi.y());
            return in_outer && !in_inner;
          },
          {}};
}

shape points(std::vector<vec3> pts, std::string name) {
  shape s;
  s.name = std::move(name);
  if (!pts.empty()) {
    s.bounds = aabb{pts.front(), pts.front()};
    for (const auto& p : pts) s.bounds = s.bounds.merged(aabb{p, p});
  }
  s.points = std::move(pts);
  return s;
}

std::vector<vec3> sample(const shape& s, real spacing, real jitter, std::uint32_t seed) {
  std::vector<vec3> out = s.points;
  if (!s.inside || !(spacing > 0)) return out;
  const vec3 e = s.bounds.size();
  ivec3 n;
  for (int a = 0; a < 3; ++a) n[a] = static_cast<int>(std::floor(e[a] / spacing + real(1e-3)));
  if ((n.array() <= 0).any()) return out;  // the shape is thinner than one spacing on some axis
  std::mt19937 rng(seed);
  std::uniform_real_distribution<real> u(-jitter * spacing, jitter * spacing);
  // Centre the lattice in the box so that symmetric shapes sample symmetrically.
  const vec3 start = s.bounds.lo + (e - n.cast<real>() * spacing) / 2 + vec3::Constant(spacing / 2);
  for (int k = 0; k < n.z(); ++k)
    for (int j = 0; j < n.y(); ++j)
      for (int i = 0; i < n.x(); ++i) {
        const vec3 p = start + vec3(real(i), real(j), real(k)) * spacing;
        if (!s.inside(p)) continue;
        out.push_back(jitter > 0 ? vec3(p + vec3(u(rng), u(rng), u(rng))) : p);
      }
  return out;
}

}  // namespace shapes

PAINTSPH_NAMESPACE_END
