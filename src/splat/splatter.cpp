#include "paintsph/splat/splatter.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include "block_bins.hpp"
#include "paintsph/core/error.hpp"
#include "paintsph/core/kernels.hpp"
#include "paintsph/core/validate.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace splat {

namespace {

// Kernels as functions of r^2, written branch-free (selects, no early returns) so the row loops
// vectorise. Callers only pass r^2 <= h^2 (up to rounding, which the clamps absorb).
// M4 written as 2 (1-q)+^3 - 8 (1/2-q)+^3, with x+ = max(x, 0) = (x + |x|) / 2: one formula on both
// intervals (it expands to 6 (q^3 - q^2) + 1 for q <= 1/2), so there is no branch or select.
struct cubic_form {
  real inv_h, sigma;
  real operator()(real r2) const noexcept {
    const real q = std::sqrt(r2) * inv_h;
    const real u = real(1) - q, v = real(0.5) - q;
    const real t = real(0.5) * (u + std::abs(u)), s = real(0.5) * (v + std::abs(v));
    return sigma * (real(2) * t * t * t - real(8) * s * s * s);
  }
};
struct wendland_form {
  real inv_h, sigma;
  real operator()(real r2) const noexcept {
    const real q = std::sqrt(r2) * inv_h;
    const real u = real(1) - q;
    const real t = real(0.5) * (u + std::abs(u));
    const real t2 = t * t;
    return sigma * t2 * t2 * (real(1) + real(4) * q);
  }
};
// 3D normalisations match core/kernels.hpp; the 2D ones make the area integral 1 (1/m^2).
cubic_form cubic3(real h) { return {real(1) / h, real(8) / (std::numbers::pi_v<real> * h * h * h)}; }
wendland_form wendland3(real h) { return {real(1) / h, real(21) / (real(2) * std::numbers::pi_v<real> * h * h * h)}; }
cubic_form cubic2(real h) { return {real(1) / h, real(40) / (real(7) * std::numbers::pi_v<real> * h * h)}; }
wendland_form wendland2(real h) { return {real(1) / h, real(7) / (std::numbers::pi_v<real> * h * h)}; }

// Kernel weights of one row of `count` nodes at x offsets x0, x0 - dx, ... from the particle (int counter:
// int -> float converts in SIMD, 64-bit unsigned does not).
template <class W>
void kernel_row(const W& kernel, real* __restrict w, int count, real x0, real dx, real ryz) {
  for (int c = 0; c < count; ++c) {
    const real d = x0 - static_cast<real>(c) * dx;
    w[c] = kernel(d * d + ryz);
  }
}
// y += a x over count values.
void axpy(real* __restrict y, const real* __restrict x, int count, real a) {
  for (int c = 0; c < count; ++c) y[c] += a * x[c];
}

// Nodes per block edge. Large blocks rarely split a particle's support between blocks (which cuts its
// rows into shorter pieces); 32 instead of 8 made the surface field pass 1.5x faster.
constexpr int block_nodes = 32;

void check_field(const particle_source& p, const field_view& f, std::size_t out_components) {
  p.validate();
  if (f.components < 1) throw config_error("field_view.components", "0", "at least 1");
  if (f.values.size() != p.positions.size() * f.components)
    throw config_error(
        "field_view.values.size()", fmt::format("{}", f.values.size()),
        fmt::format("positions.size() * components = {} * {} = {}", p.positions.size(), f.components, p.positions.size() * f.components));
  if (out_components != f.components)
    throw config_error("splat output components", fmt::format("{}", out_components),
                       fmt::format("field_view.components = {}", f.components));
}

template <class W>
void splat_blocks(const detail::block_bins& bins, const std::vector<real>& volume, const field_view& f, const splat_settings& s,
                  const W& kernel, const ivec3& dims, real dx, std::span<real> out) {
  const std::size_t C = f.components;
  const real h2 = s.support * s.support;
  const bool shepard = s.mode == normalization::shepard;
  const auto nx = static_cast<std::size_t>(dims.x()), ny = static_cast<std::size_t>(dims.y());
  detail::for_each_block(bins, [&](const ivec3& b) {
    const ivec3 lo = bins.block_lo(b), hi = bins.block_hi(b);
    const ivec3 ext = hi - lo;
    auto node = [&](int i, int j, int k) {
      return (static_cast<std::size_t>(k) * ny + static_cast<std::size_t>(j)) * nx + static_cast<std::size_t>(i);
    };
    for (int k = lo.z(); k < hi.z(); ++k)
      for (int j = lo.y(); j < hi.y(); ++j)
        std::fill_n(out.begin() + static_cast<std::ptrdiff_t>(node(lo.x(), j, k) * C), static_cast<std::size_t>(ext.x()) * C, real(0));
    std::vector<real> wsum(shepard ? static_cast<std::size_t>(ext.x() * ext.y() * ext.z()) : 0, real(0));
    std::vector<real> wrow(static_cast<std::size_t>(ext.x()));
    auto lidx = [&](int i, int j, int k) {
      return (static_cast<std::size_t>(k - lo.z()) * static_cast<std::size_t>(ext.y()) + static_cast<std::size_t>(j - lo.y())) *
                 static_cast<std::size_t>(ext.x()) +
             static_cast<std::size_t>(i - lo.x());
    };
    bins.for_each_candidate(b, [&](std::uint32_t pj, const vec3& q, const ivec3& nlo, const ivec3& nhi) {
      const real v = volume[pj];
      const real* a = f.values.data() + static_cast<std::size_t>(pj) * C;
      for (int k = nlo.z(); k <= nhi.z(); ++k) {
        const real dz = q.z() - static_cast<real>(k) * dx;
        for (int j = nlo.y(); j <= nhi.y(); ++j) {
          const real dy = q.y() - static_cast<real>(j) * dx;
          const real ryz = dy * dy + dz * dz;
          if (ryz >= h2) continue;
          // The whole clipped box row: the branch-free kernel is exactly 0 outside the support, and trimming
          // each row to the exact run (a sqrt and two roundings per row) measured 1.5x slower overall.
          const int i0 = nlo.x(), i1 = nhi.x();
          if (i1 < i0) continue;
          const int count = i1 - i0 + 1;
          kernel_row(kernel, wrow.data(), count, q.x() - static_cast<real>(i0) * dx, dx, ryz);
          real* row = out.data() + node(i0, j, k) * C;
          if (C == 1) {
            axpy(row, wrow.data(), count, v * a[0]);
          } else {
            for (int c = 0; c < count; ++c) {
              const real w = v * wrow[static_cast<std::size_t>(c)];
              real* o = row + static_cast<std::size_t>(c) * C;
              for (std::size_t comp = 0; comp < C; ++comp) o[comp] += w * a[comp];
            }
          }
          if (shepard) {
            real* ws = wsum.data() + lidx(i0, j, k);
            axpy(ws, wrow.data(), count, v);
          }
        }
      }
    });
    if (!shepard) return;
    for (int k = lo.z(); k < hi.z(); ++k)
      for (int j = lo.y(); j < hi.y(); ++j)
        for (int i = lo.x(); i < hi.x(); ++i) {
          const real w =
              wsum[(static_cast<std::size_t>(k - lo.z()) * static_cast<std::size_t>(ext.y()) + static_cast<std::size_t>(j - lo.y())) *
                       static_cast<std::size_t>(ext.x()) +
                   static_cast<std::size_t>(i - lo.x())];
          real* o = out.data() + node(i, j, k) * C;
          if (w >= s.min_weight && w > real(0)) {
            const real inv = real(1) / w;
            for (std::size_t c = 0; c < C; ++c) o[c] *= inv;
          } else {
            for (std::size_t c = 0; c < C; ++c) o[c] = real(0);
          }
        }
  });
}

std::vector<real> volumes(const particle_source& p) {
  std::vector<real> v(p.positions.size());
  for (std::size_t j = 0; j < v.size(); ++j) {
    const bool used = p.skip.empty() || p.skip[j] == 0;
    if (!used || !all_finite(p.positions[j])) continue;
    if (p.uniform_volume > real(0)) {
      v[j] = p.uniform_volume;
      continue;
    }
    const real m = p.masses[j], rho = p.densities[j];
    // Checked before dividing: a zero density must not reach the division (FP traps in tests).
    if (!(std::isfinite(m) && m > real(0) && std::isfinite(rho) && rho > real(0))) {
      throw config_error(fmt::format("particle_source particle {} mass / density", j), fmt::format("{} kg / {} kg/m^3", m, rho),
                         "finite mass > 0 and density > 0 (compute densities first, or set uniform_volume)");
    }
    v[j] = m / rho;
  }
  return v;
}

template <class Run>
void dispatch(const splat_settings& s, bool plane, Run&& run) {
  if (plane) {
    if (s.kernel == kernel_kind::cubic_spline)
      run(cubic2(s.support));
    else
      run(wendland2(s.support));
  } else {
    if (s.kernel == kernel_kind::cubic_spline)
      run(cubic3(s.support));
    else
      run(wendland3(s.support));
  }
}

}  // namespace

void particle_source::validate() const {
  if (positions.size() >= std::size_t{0xffffffffu})
    throw config_error("particle_source.positions.size()", fmt::format("{}", positions.size()), "fewer than 2^32 - 1 particles");
  if (!std::isfinite(uniform_volume) || uniform_volume < real(0))
    throw config_error("particle_source.uniform_volume", fmt::format("{}", uniform_volume),
                       "a finite value >= 0 m^3 (0 = use masses / densities)");
  if (uniform_volume == real(0)) {
    if (masses.size() != positions.size())
      throw config_error("particle_source.masses.size()", fmt::format("{}", masses.size()),
                         fmt::format("positions.size() = {} (or set uniform_volume > 0)", positions.size()));
    if (densities.size() != positions.size())
      throw config_error("particle_source.densities.size()", fmt::format("{}", densities.size()),
                         fmt::format("positions.size() = {} (or set uniform_volume > 0)", positions.size()));
  }
  if (!skip.empty() && skip.size() != positions.size())
    throw config_error("particle_source.skip.size()", fmt::format("{}", skip.size()),
                       fmt::format("0 or positions.size() = {}", positions.size()));
}

void splat_settings::validate() const {
  validate::positive("splat_settings.support", support);
  validate::non_negative("splat_settings.min_weight", min_weight);
  if (!(plane_distance > real(0)))
    throw config_error("splat_settings.plane_distance", fmt::format("{}", plane_distance), "a value > 0 m (infinity = whole column)");
  if (kernel != kernel_kind::cubic_spline && kernel != kernel_kind::wendland_c2)
    throw config_error("splat_settings.kernel", fmt::format("{}", static_cast<int>(kernel)), "cubic_spline or wendland_c2");
  if (mode != normalization::shepard && mode != normalization::raw)
    throw config_error("splat_settings.mode", fmt::format("{}", static_cast<int>(mode)), "shepard or raw");
}

void splat_to_grid(const particle_source& particles, const field_view& field, const splat_settings& settings, grid3& out) {
  settings.validate();
  out.spec().validate(out.components());
  check_field(particles, field, out.components());
  const std::vector<real> vol = volumes(particles);
  std::vector<vec3> local(particles.positions.size());
  const real nan = std::numeric_limits<real>::quiet_NaN();
  for (std::size_t j = 0; j < local.size(); ++j) {
    const bool used = particles.skip.empty() || particles.skip[j] == 0;
    local[j] = used ? vec3(particles.positions[j] - out.origin()) : vec3::Constant(nan);
  }
  detail::block_bins bins;
  const int block = std::max(block_nodes, static_cast<int>(std::ceil(2 * settings.support / out.spacing())));
  bins.build(local, out.dims(), out.spacing(), settings.support, block);
  dispatch(settings, false,
           [&](const auto& kernel) { splat_blocks(bins, vol, field, settings, kernel, out.dims(), out.spacing(), out.values()); });
}

grid3 splat_to_grid(const particle_source& particles, const field_view& field, const grid_spec& spec, const splat_settings& settings) {
  if (field.components < 1) throw config_error("field_view.components", "0", "at least 1");
  grid3 g(spec, field.components);
  splat_to_grid(particles, field, settings, g);
  return g;
}

void splat_to_plane(const particle_source& particles, const field_view& field, const splat_settings& settings, map2& out) {
  settings.validate();
  out.spec().validate(out.components());
  check_field(particles, field, out.components());
  const std::vector<real> vol = volumes(particles);
  const plane_spec& ps = out.spec();
  const vec3 n = ps.normal();
  std::vector<vec3> local(particles.positions.size());
  const real nan = std::numeric_limits<real>::quiet_NaN();
  for (std::size_t j = 0; j < local.size(); ++j) {
    const bool used = particles.skip.empty() || particles.skip[j] == 0;
    const vec3 d = particles.positions[j] - ps.origin;
    if (used && all_finite(d) && std::abs(d.dot(n)) <= settings.plane_distance) {
      local[j] = vec3(d.dot(ps.u_axis), d.dot(ps.v_axis), real(0));
    } else {
      local[j] = vec3::Constant(nan);
    }
  }
  const ivec3 dims(ps.dims[0], ps.dims[1], 1);
  detail::block_bins bins;
  const int block = std::max(2 * block_nodes, static_cast<int>(std::ceil(2 * settings.support / ps.spacing)));
  bins.build(local, dims, ps.spacing, settings.support, block);
  dispatch(settings, true, [&](const auto& kernel) { splat_blocks(bins, vol, field, settings, kernel, dims, ps.spacing, out.values()); });
}

map2 splat_to_plane(const particle_source& particles, const field_view& field, const plane_spec& spec, const splat_settings& settings) {
  if (field.components < 1) throw config_error("field_view.components", "0", "at least 1");
  map2 m(spec, field.components);
  splat_to_plane(particles, field, settings, m);
  return m;
}

}  // namespace splat

PAINTSPH_NAMESPACE_END
