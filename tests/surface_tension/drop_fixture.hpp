#pragma once
// Free drops and resting drops for the surface tension tests: building them, and measuring their shape.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <paintsph/paintsph.hpp>

namespace surface_tension_test {

namespace ps = paintsph;
using ps::real;
using ps::vec3;

/// PCISPH + explicit viscosity + Akinci surface tension.
using akinci_policies =
    ps::policies<ps::neighbor::uniform_grid, ps::pressure::pcisph, ps::viscosity::explicit_laplacian, ps::elasticity::none,
                 ps::diffusion::none, ps::absorption::none, ps::kernels::cubic_spline, ps::surface_tension::akinci>;
using akinci_sim = ps::basic_simulation<akinci_policies>;

/// Water-like liquid of surface tension gamma (N/m) and kinematic viscosity nu (m^2/s).
inline ps::fluid_material liquid(real gamma, real nu) {
  ps::fluid_material m;
  m.name = "liquid";
  m.surface_tension = gamma;
  m.kinematic_viscosity = nu;
  return m;
}

/// Solid ellipsoid with semi-axes (a, b, b) along (x, y, z) about c, m.
inline ps::shape ellipsoid(const vec3& c, real a, real b) {
  ps::shape e;
  e.name = "ellipsoid";
  e.bounds = {c - vec3(a, b, b), c + vec3(a, b, b)};
  e.inside = [c, a, b](const vec3& p) {
    const vec3 q = p - c;
    return (q.x() * q.x()) / (a * a) + (q.y() * q.y() + q.z() * q.z()) / (b * b) <= 1;
  };
  return e;
}

/// Mass-weighted centre, m.
inline vec3 centre_of_mass(const ps::particle_set& p) {
  vec3 c = vec3::Zero();
  real mt = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    c += p.masses()[i] * p.positions()[i];
    mt += p.masses()[i];
  }
  return c / mt;
}

/// Total linear momentum, kg m/s, and the sum of |m v| (its natural scale), kg m/s.
struct momentum {
  vec3 total = vec3::Zero();
  real magnitude = 0;
};
inline momentum linear_momentum(const ps::particle_set& p) {
  momentum r;
  for (std::size_t i = 0; i < p.size(); ++i) {
    r.total += p.masses()[i] * p.velocities()[i];
    r.magnitude += p.masses()[i] * p.velocities()[i].norm();
  }
  return r;
}

/// <x^2> - (<y^2> + <z^2>) / 2 about the centre of mass, m^2: > 0 for a drop elongated along x.
inline real elongation(const ps::particle_set& p) {
  const vec3 c = centre_of_mass(p);
  double xx = 0, yz = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const vec3 q = p.positions()[i] - c;
    xx += static_cast<double>(q.x() * q.x());
    yz += 0.5 * static_cast<double>(q.y() * q.y() + q.z() * q.z());
  }
  return static_cast<real>((xx - yz) / static_cast<double>(p.size()));
}

/// Radius of the sphere of the drop's volume, N s^3, m.
inline real equivalent_radius(std::size_t n, real s) {
  return std::cbrt(real(3) * static_cast<real>(n) * s * s * s / (real(4) * std::numbers::pi_v<real>));
}

/// Asphericity of a free drop: the surface particles (fewer than 0.7 of the largest neighbour count) are binned
/// into cones of half-angle 20 degrees about the 26 directions of a cube's faces, edges and corners (where a cube
/// is farthest from a sphere: radius 1, sqrt 2, sqrt 3 times the half edge); with R_d the mean distance from the
/// centre of the surface particles in cone d, asphericity = (max R_d - min R_d) / mean R_d (a cube: 0.55).
/// raw_spread is the same over all surface particles, lattice roughness included.
struct shape_measure {
  real asphericity = 0;
  real raw_spread = 0;
  std::size_t surface = 0;
};
inline shape_measure asphericity(const ps::particle_set& p, const ps::neighbor::neighbor_lists& nl) {
  const vec3 c = centre_of_mass(p);
  std::size_t most = 0;
  for (std::size_t i = 0; i < p.size(); ++i) most = std::max(most, nl.of(i).size());
  std::vector<vec3> dirs;
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int d = -1; d <= 1; ++d)
        if (a != 0 || b != 0 || d != 0) dirs.push_back(vec3(real(a), real(b), real(d)).normalized());
  std::vector<double> sum(dirs.size(), 0.0);
  std::vector<int> count(dirs.size(), 0);
  shape_measure r;
  real rmin = 1e30f, rmax = 0;
  double rsum = 0;
  const real cos_cone = std::cos(real(20) * std::numbers::pi_v<real> / 180);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (static_cast<real>(nl.of(i).size()) >= real(0.7) * static_cast<real>(most)) continue;
    const vec3 q = p.positions()[i] - c;
    const real rad = q.norm();
    ++r.surface;
    rmin = std::min(rmin, rad);
    rmax = std::max(rmax, rad);
    rsum += static_cast<double>(rad);
    for (std::size_t k = 0; k < dirs.size(); ++k)
      if (q.dot(dirs[k]) >= cos_cone * rad) {
        sum[k] += static_cast<double>(rad);
        ++count[k];
      }
  }
  double lo = 1e30, hi = 0, mean = 0;
  int used = 0;
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    if (count[k] == 0) continue;
    const double v = sum[k] / count[k];
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    mean += v;
    ++used;
  }
  if (used > 0) r.asphericity = static_cast<real>((hi - lo) / (mean / used));
  if (r.surface > 0) r.raw_spread = static_cast<real>((rmax - rmin) / (rsum / static_cast<double>(r.surface)));
  return r;
}

/// Zero crossings of a sampled signal (linear interpolation), s.
inline std::vector<double> zero_crossings(const std::vector<double>& t, const std::vector<double>& y) {
  std::vector<double> z;
  for (std::size_t k = 1; k < y.size(); ++k)
    if ((y[k - 1] < 0) != (y[k] < 0)) z.push_back(t[k - 1] + (t[k] - t[k - 1]) * y[k - 1] / (y[k - 1] - y[k]));
  return z;
}

}  // namespace surface_tension_test
