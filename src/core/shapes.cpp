#include "paintsph/core/shapes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "paintsph/core/error.hpp"
#include "paintsph/core/validate.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace shapes {

shape box(const vec3& lo, const vec3& hi) {
  return {
      "box", aabb{lo, hi}, [lo, hi](const vec3& p) { return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all(); }, {}, {}};
}

shape sphere(const vec3& centre, real radius) {
  return {"sphere",
          aabb{centre - vec3::Constant(radius), centre + vec3::Constant(radius)},
          [centre, radius](const vec3& p) { return (p - centre).squaredNorm() <= radius * radius; },
          {},
          {}};
}

shape cylinder(const vec3& base_centre, real radius, real height) {
  return {"cylinder",
          aabb{base_centre - vec3(radius, 0, radius), base_centre + vec3(radius, height, radius)},
          [base_centre, radius, height](const vec3& p) {
            const vec3 d = p - base_centre;
            return d.y() >= 0 && d.y() <= height && d.x() * d.x() + d.z() * d.z() <= radius * radius;
          },
          {},
          {}};
}

shape union_of(std::vector<shape> parts) {
  shape u;
  u.name = "union";
  if (parts.empty()) return u;
  u.bounds = parts.front().bounds;
  std::vector<shape> analytic;
  bool own_lattice = false;
  for (auto& p : parts) {
    u.bounds = u.bounds.merged(p.bounds);
    u.points.insert(u.points.end(), p.points.begin(), p.points.end());
    own_lattice = own_lattice || (p.lattice && p.points.empty());
    if ((p.inside || p.lattice) && p.points.empty()) analytic.push_back(std::move(p));
  }
  if (!analytic.empty()) {
    u.inside = [analytic](const vec3& p) {
      for (const auto& s : analytic)
        if (s.inside && s.inside(p)) return true;
      return false;
    };
  }
  // With a part that has its own lattice (a container), every part keeps its own sampling.
  if (own_lattice) {
    u.lattice = [analytic](real spacing) {
      std::vector<vec3> out;
      for (const auto& s : analytic) {
        const std::vector<vec3> part = sample(s, spacing);
        out.insert(out.end(), part.begin(), part.end());
      }
      return out;
    };
  }
  return u;
}

shape container(const vec3& lo, const vec3& hi, real wall, bool open_top) {
  validate::non_negative("container.wall", wall);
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
          {},
          [lo, hi, wall, open_top](real spacing) {
            const double want = std::floor(static_cast<double>(wall) / static_cast<double>(spacing) + 1e-3);
            if (!(want < static_cast<double>(max_points)))
              throw config_error("container.wall", fmt::format("{} m ({:.3g} layers of the spacing {} m)", wall, want, spacing),
                                 fmt::format("at most shapes::max_points = {} layers", max_points));
            const int layers = std::max(1, static_cast<int>(want));
            // Count the wall points (all lattice points minus the interior ones) before allocating any.
            double all = 1, interior = 1;
            for (int a = 0; a < 3; ++a) {
              const double n = std::max(0.0, std::floor(static_cast<double>(hi[a] - lo[a]) / static_cast<double>(spacing) + 1e-3));
              all *= n + static_cast<double>(layers) * (a == 1 && open_top ? 1 : 2);
              interior *= n;
            }
            if (!(all - interior <= static_cast<double>(max_points)))
              throw config_error("container", fmt::format("{:.3g} wall points at spacing {} m", all - interior, spacing),
                                 fmt::format("at most shapes::max_points = {} points", max_points));
            // Per axis: wall coordinates below lo, the interior sampled like a box, wall coordinates above hi
            // (none above hi.y for an open top); `is_wall` marks the wall ones.
            std::array<std::vector<real>, 3> c;
            std::array<std::vector<bool>, 3> is_wall;
            for (int a = 0; a < 3; ++a) {
              const auto ua = static_cast<std::size_t>(a);
              for (int k = layers - 1; k >= 0; --k) {
                c[ua].push_back(lo[a] - (static_cast<real>(k) + real(0.5)) * spacing);
                is_wall[ua].push_back(true);
              }
              const real e = hi[a] - lo[a];
              const int n = static_cast<int>(std::floor(e / spacing + real(1e-3)));
              const real start = lo[a] + (e - static_cast<real>(n) * spacing) / 2 + spacing / 2;
              for (int i = 0; i < n; ++i) {
                c[ua].push_back(start + static_cast<real>(i) * spacing);
                is_wall[ua].push_back(false);
              }
              if (a == 1 && open_top) continue;
              for (int k = 0; k < layers; ++k) {
                c[ua].push_back(hi[a] + (static_cast<real>(k) + real(0.5)) * spacing);
                is_wall[ua].push_back(true);
              }
            }
            std::vector<vec3> out;
            for (std::size_t k = 0; k < c[2].size(); ++k)
              for (std::size_t j = 0; j < c[1].size(); ++j)
                for (std::size_t i = 0; i < c[0].size(); ++i)
                  if (is_wall[0][i] || is_wall[1][j] || is_wall[2][k]) out.emplace_back(c[0][i], c[1][j], c[2][k]);
            return out;
          }};
}

shape points(std::vector<vec3> pts, std::string name) {
  for (std::size_t i = 0; i < pts.size(); ++i) validate::finite(fmt::format("{}.points[{}]", name, i), pts[i]);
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
  validate::positive("shapes::sample.spacing", spacing);
  validate::in_range("shapes::sample.jitter", jitter, real(0), real(0.49));
  std::vector<vec3> out = s.points;
  if ((s.inside || s.lattice) && s.points.empty()) {
    validate::finite(s.name + ".bounds.lo", s.bounds.lo);
    validate::finite(s.name + ".bounds.hi", s.bounds.hi);
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<real> u(-jitter * spacing, jitter * spacing);
  if (s.lattice && s.points.empty()) {
    for (const vec3& p : s.lattice(spacing)) out.push_back(jitter > 0 ? vec3(p + vec3(u(rng), u(rng), u(rng))) : p);
    return out;
  }
  if (!s.inside) return out;
  const vec3 e = s.bounds.size();
  double nd[3];
  for (int a = 0; a < 3; ++a) nd[a] = std::floor(static_cast<double>(e[a]) / static_cast<double>(spacing) + 1e-3);
  if (nd[0] <= 0 || nd[1] <= 0 || nd[2] <= 0) return out;  // the shape is thinner than one spacing on some axis
  if (nd[0] * nd[1] * nd[2] > static_cast<double>(max_points))
    throw config_error(s.name, fmt::format("{:.3g} lattice points in its bounding box at spacing {} m", nd[0] * nd[1] * nd[2], spacing),
                       fmt::format("at most shapes::max_points = {} points", max_points));
  ivec3 n;
  for (int a = 0; a < 3; ++a) n[a] = static_cast<int>(nd[a]);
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
