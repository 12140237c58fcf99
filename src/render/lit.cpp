#include "paintsph/render/lit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "paintsph/core/error.hpp"
#include "paintsph/core/parallel.hpp"
#include "paintsph/core/validate.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace render {

namespace {

constexpr std::size_t max_pixels = std::size_t{1} << 28;

void check_size(const char* field, std::size_t w, std::size_t h) {
  if (w == 0 || h == 0 || w > max_pixels / h)
    throw config_error(field, fmt::format("{} x {}", w, h), fmt::format("at least 1 x 1 and at most {} pixels", max_pixels));
}

// --- noise: integer hashes of lattice points, so the texture is the same on every machine and thread count -----

std::uint64_t mix64(std::uint64_t z) {  // splitmix64's finaliser
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::uint64_t hash3(std::int64_t a, std::int64_t b, std::uint64_t c) {
  return mix64(mix64(mix64(c) ^ static_cast<std::uint64_t>(a)) ^ (static_cast<std::uint64_t>(b) * 0x9e3779b97f4a7c15ULL));
}

double unit(std::uint64_t h) { return static_cast<double>(h >> 11) * 0x1p-53; }  // [0, 1)

double fade(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }  // quintic: C2 between lattice cells

// Value noise in [0, 1) at (x, y) in lattice units.
double value_noise(double x, double y, std::uint64_t seed) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  const double u = fade(x - fx), v = fade(y - fy);
  const double a = unit(hash3(ix, iy, seed)), b = unit(hash3(ix + 1, iy, seed));
  const double c = unit(hash3(ix, iy + 1, seed)), d = unit(hash3(ix + 1, iy + 1, seed));
  return (a + (b - a) * u) + ((c + (d - c) * u) - (a + (b - a) * u)) * v;
}

// Distance to the nearest of one jittered point per lattice cell (Worley's F1), in lattice units.
double cell_distance(double x, double y, std::uint64_t seed) {
  const auto ix = static_cast<std::int64_t>(std::floor(x)), iy = static_cast<std::int64_t>(std::floor(y));
  double best = 4.0;
  for (std::int64_t j = iy - 1; j <= iy + 1; ++j)
    for (std::int64_t i = ix - 1; i <= ix + 1; ++i) {
      const std::uint64_t h = hash3(i, j, seed);
      const double px = static_cast<double>(i) + unit(h), py = static_cast<double>(j) + unit(mix64(h));
      best = std::min(best, (x - px) * (x - px) + (y - py) * (y - py));
    }
  return std::sqrt(best);
}

// Cold press, in [0, 1]: rounded bumps (domes over Worley cells of grain_size) with finer value-noise octaves.
double cold_press(double x, double y, const paper_settings& s) {
  const double g = static_cast<double>(s.grain_size), r = static_cast<double>(s.roughness);
  const double d = cell_distance(x / g, y / g, s.seed);
  const double dome = std::max(0.0, 1.0 - d * d);  // 1 at a bump's centre, 0 at about a cell away
  double sum = dome, weight = 1.0, amp = r, f = 2.0 / g;
  for (int o = 1; o < s.octaves; ++o) {
    sum += amp * value_noise(x * f, y * f, s.seed + static_cast<std::uint64_t>(o));
    weight += amp;
    amp *= r;
    f *= 2.0;
  }
  return std::clamp(sum / weight, 0.0, 1.0);
}

// Plain-weave canvas, in [0, 1]: warp threads along y (columns), weft along x (rows), each passing over one and
// under the next; warp i is over weft j when i + j is even.
double canvas(double x, double y, const paper_settings& s) {
  const double p = static_cast<double>(s.grain_size), r = static_cast<double>(s.roughness), pi = std::numbers::pi;
  const double u = x / p, v = y / p;
  const double fu = std::floor(u), fv = std::floor(v);
  const auto i = static_cast<std::int64_t>(fu), j = static_cast<std::int64_t>(fv);
  // Thread cross-section: a rounded profile over 92% of the pitch (gaps between threads), 0 at its edges.
  const auto profile = [](double f) {
    const double t = (f - 0.5) / 0.46, e = 1.0 - t * t;
    return e > 0.0 ? std::pow(e, 0.35) : 0.0;
  };
  // Slubs: each thread a little thicker or thinner, varying slowly along it.
  const double warp_slub = 1.0 + r * (value_noise(static_cast<double>(i) * 7.31, v * 0.25, s.seed ^ 0x5a5aULL) - 0.5);
  const double weft_slub = 1.0 + r * (value_noise(u * 0.25, static_cast<double>(j) * 7.31, s.seed ^ 0xa5a5ULL) - 0.5);
  const double warp = profile(u - fu) * warp_slub * (0.6 + 0.4 * std::cos(pi * (v - 0.5 + static_cast<double>(i))));
  const double weft = profile(v - fv) * weft_slub * (0.6 - 0.4 * std::cos(pi * (u - 0.5 + static_cast<double>(j))));
  // Fibres: fine noise along the threads.
  const double fibre = r * 0.15 * (value_noise(u * 6.0, v * 6.0, s.seed) - 0.5);
  return std::clamp((std::max(warp, weft) + fibre) / (1.0 + 0.5 * r), 0.0, 1.0);
}

// --- shadows ------------------------------------------------------------------------------------------------------

// Shadow-skip tiles: a pyramid of maxima over tiles of 8 and 64 pixels.
constexpr std::size_t tile_sizes[] = {8, 64};
constexpr std::size_t levels = std::size(tile_sizes);

// What the light march needs, in pixel units (heights divided by the pixel size).
struct march {
  const real* h = nullptr;  // scaled heights
  std::size_t w = 0, hgt = 0;
  double dx = 0, dy = 0;           // unit step toward the light in the image plane
  double tan_lo = 0, tan_hi = 0;   // horizons at which the light starts to be hidden / is hidden
  double elevation = 0, size = 0;  // light elevation and angular diameter, radians
  // Per level, the max height over each tile and its +x, +y neighbour pixels (what a bilinear sample whose
  // lower-left pixel lies in the tile can reach).
  std::vector<real> tile_max[levels];
  std::size_t tiles_x[levels]{};
  double global_max = 0;
};

double sample(const march& m, double qx, double qy) {
  const auto ix = std::min(static_cast<std::size_t>(qx), m.w - 1), iy = std::min(static_cast<std::size_t>(qy), m.hgt - 1);
  const std::size_t ix1 = std::min(ix + 1, m.w - 1), iy1 = std::min(iy + 1, m.hgt - 1);
  const double fx = qx - static_cast<double>(ix), fy = qy - static_cast<double>(iy);
  const double a = m.h[iy * m.w + ix], b = m.h[iy * m.w + ix1], c = m.h[iy1 * m.w + ix], d = m.h[iy1 * m.w + ix1];
  const double top = a + (b - a) * fx, bottom = c + (d - c) * fx;
  return top + (bottom - top) * fy;
}

// Steps along the ray from (qx, qy) to the first sample outside the tile of edge `size` holding pixel (ix, iy).
// The sample on the far boundary may belong to the tile (it is then tested, not skipped).
std::size_t steps_out_of(const march& m, double qx, double qy, std::size_t ix, std::size_t iy, std::size_t size) {
  const double x0 = static_cast<double>(ix / size * size), y0 = static_cast<double>(iy / size * size), s = static_cast<double>(size);
  constexpr double never = std::numeric_limits<double>::infinity();
  const double ex = m.dx > 0.0 ? (x0 + s - qx) / m.dx : m.dx < 0.0 ? (qx - x0) / -m.dx : never;
  const double ey = m.dy > 0.0 ? (y0 + s - qy) / m.dy : m.dy < 0.0 ? (qy - y0) / -m.dy : never;
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(std::min(ex, ey) - 1e-6)));
}

// Visibility of the light from pixel (x, y), in [0, 1].
double visibility(const march& m, std::size_t x, std::size_t y) {
  const double h0 = m.h[y * m.w + x];
  double best = -std::numeric_limits<double>::infinity();  // steepest tan(elevation) of the surface seen so far
  double thresh = m.tan_lo;                                // samples at or below this slope cannot change vis
  const double xmax = static_cast<double>(m.w - 1), ymax = static_cast<double>(m.hgt - 1);
  for (std::size_t k = 1;;) {
    const double t = static_cast<double>(k);
    if (m.global_max - h0 <= thresh * t) break;  // nothing further along is high enough
    const double qx = static_cast<double>(x) + t * m.dx, qy = static_cast<double>(y) + t * m.dy;
    if (!(qx >= 0.0 && qy >= 0.0 && qx <= xmax && qy <= ymax)) break;  // off the sheet
    const auto ix = static_cast<std::size_t>(qx), iy = static_cast<std::size_t>(qy);
    // Every sample left in a tile is farther away and no higher than its max: skip the largest tile that cannot
    // raise the horizon above thresh.
    std::size_t skip = 0;
    for (std::size_t l = levels; l-- > 0 && skip == 0;) {
      const std::size_t size = tile_sizes[l];
      if (static_cast<double>(m.tile_max[l][iy / size * m.tiles_x[l] + ix / size]) - h0 <= thresh * t)
        skip = steps_out_of(m, qx, qy, ix, iy, size);
    }
    if (skip > 0) {
      k += skip;
      continue;
    }
    const double slope = (sample(m, qx, qy) - h0) / t;
    if (slope > best) {
      best = slope;
      if (best >= m.tan_hi) return 0.0;
      thresh = std::max(thresh, best);
    }
    ++k;
  }
  if (best <= m.tan_lo) return 1.0;
  if (m.size <= 0.0) return best < m.tan_hi ? 1.0 : 0.0;
  return std::clamp((m.elevation - std::atan(best)) / m.size + 0.5, 0.0, 1.0);
}

}  // namespace

// --- paper --------------------------------------------------------------------------------------------------------

void paper_settings::validate() const {
  check_size("paper_settings.width x height", width, height);
  validate::positive("paper_settings.pixel_size", pixel_size);
  if (kind != paper_kind::cold_press && kind != paper_kind::canvas)
    throw config_error("paper_settings.kind", fmt::format("{}", static_cast<int>(kind)), "paper_kind::cold_press or paper_kind::canvas");
  validate::in_range("paper_settings.relief", relief, real(0), real(0.01));
  validate::positive("paper_settings.grain_size", grain_size);
  // Finer than two pixels the grain only aliases (and lattice coordinates could overflow).
  if (pixel_size > 0 && !(grain_size >= 2 * pixel_size))
    throw config_error("paper_settings.grain_size", fmt::format("{}", grain_size),
                       fmt::format("at least 2 pixels = {} m (pixel_size = {} m)", 2 * pixel_size, pixel_size));
  validate::in_range("paper_settings.octaves", octaves, 1, 12);
  validate::in_range("paper_settings.roughness", roughness, real(0), real(1));
  for (std::size_t c = 0; c < 3; ++c) validate::in_range(fmt::format("paper_settings.albedo[{}]", c), albedo[c], real(0), real(1));
  validate::in_range("paper_settings.albedo_variation", albedo_variation, real(0), real(1));
}

paper_surface paper_texture(const paper_settings& s) {
  s.validate();
  paper_surface out;
  out.width = s.width;
  out.height = s.height;
  out.heights.resize(s.width * s.height);
  out.albedo.resize(3 * s.width * s.height);
  const double px = static_cast<double>(s.pixel_size), relief = static_cast<double>(s.relief);
  const double var = static_cast<double>(s.albedo_variation);
  parallel_for_ranges(s.height, 4, [&](std::size_t y0, std::size_t y1) {
    for (std::size_t y = y0; y < y1; ++y)
      for (std::size_t x = 0; x < s.width; ++x) {
        // Pixel centres, m.
        const double wx = (static_cast<double>(x) + 0.5) * px, wy = (static_cast<double>(y) + 0.5) * px;
        const double n = s.kind == paper_kind::canvas ? canvas(wx, wy, s) : cold_press(wx, wy, s);
        const std::size_t p = y * s.width + x;
        out.heights[p] = static_cast<real>(relief * n);
        const double shade = 1.0 - var * (1.0 - n);
        for (std::size_t c = 0; c < 3; ++c) out.albedo[3 * p + c] = static_cast<real>(static_cast<double>(s.albedo[c]) * shade);
      }
  });
  return out;
}

// --- lit renderer -------------------------------------------------------------------------------------------------

void lit_settings::validate() const {
  validate::positive("lit_settings.pixel_size", pixel_size);
  if (!(all_finite(to_light) && to_light.z() > 0))
    throw config_error("lit_settings.to_light", fmt::format("({}, {}, {})", to_light.x(), to_light.y(), to_light.z()),
                       "finite components with z > 0 (a light above the sheet)");
  validate::non_negative("lit_settings.light", light);
  validate::non_negative("lit_settings.ambient", ambient);
  if (!(light + ambient > 0))
    throw config_error("lit_settings.light + lit_settings.ambient", fmt::format("{}", light + ambient), "a value > 0 (some light)");
  validate::non_negative("lit_settings.specular", specular);
  validate::in_range("lit_settings.shininess", shininess, real(1), real(1e4));
  validate::in_range("lit_settings.gloss", gloss, real(0), real(1));
  validate::non_negative("lit_settings.height_scale", height_scale);
  validate::in_range("lit_settings.light_size", light_size, real(0), real(60));
  validate::positive("lit_settings.exposure", exposure);
  const double xy = std::hypot(static_cast<double>(to_light.x()), static_cast<double>(to_light.y()));
  const double elevation_deg = std::atan2(static_cast<double>(to_light.z()), xy) * 180.0 / std::numbers::pi;
  if (!(static_cast<double>(light_size) < 2.0 * elevation_deg))
    throw config_error(
        "lit_settings.light_size", fmt::format("{}", light_size),
        fmt::format("less than twice the light's elevation of {:.2f} degrees (the whole light above the sheet)", elevation_deg));
}

std::vector<real> lit_radiance(const lit_input& in, const lit_settings& s) {
  s.validate();
  check_size("lit_input.width x height", in.width, in.height);
  const std::size_t w = in.width, hgt = in.height, n = w * hgt;
  if (in.heights.size() != n)
    throw config_error("lit_input.heights.size()", fmt::format("{}", in.heights.size()), fmt::format("width * height = {}", n));
  if (in.albedo.size() != 3 * n)
    throw config_error("lit_input.albedo.size()", fmt::format("{}", in.albedo.size()), fmt::format("3 * width * height = {}", 3 * n));
  if (!in.gloss.empty() && in.gloss.size() != n)
    throw config_error("lit_input.gloss.size()", fmt::format("{}", in.gloss.size()), fmt::format("0 or width * height = {}", n));
  for (std::size_t p = 0; p < n; ++p)
    if (!std::isfinite(in.heights[p]))
      throw config_error(fmt::format("lit_input.heights[{}] (pixel ({}, {}))", p, p % w, p / w), fmt::format("{}", in.heights[p]),
                         "a finite height, m");
  for (std::size_t i = 0; i < 3 * n; ++i)
    if (!std::isfinite(in.albedo[i]))
      throw config_error(fmt::format("lit_input.albedo[{}] (pixel ({}, {}))", i, (i / 3) % w, (i / 3) / w), fmt::format("{}", in.albedo[i]),
                         "a finite reflectance (clamped to [0, 1])");
  for (std::size_t p = 0; p < in.gloss.size(); ++p)
    if (!(in.gloss[p] >= 0 && in.gloss[p] <= 1))
      throw config_error(fmt::format("lit_input.gloss[{}] (pixel ({}, {}))", p, p % w, p / w), fmt::format("{}", in.gloss[p]),
                         "a value in [0, 1]");

  // Heights in pixel units, exaggerated: slopes and shadow tests are then plain ratios.
  const double scale = static_cast<double>(s.height_scale) / static_cast<double>(s.pixel_size);
  std::vector<real> hp(n);
  for (std::size_t p = 0; p < n; ++p) {
    hp[p] = static_cast<real>(static_cast<double>(in.heights[p]) * scale);
    if (!std::isfinite(hp[p]))
      throw config_error(fmt::format("lit_input.heights[{}] (pixel ({}, {}))", p, p % w, p / w), fmt::format("{}", in.heights[p]),
                         "a height whose height_scale / pixel_size multiple is finite");
  }

  const Eigen::Vector3d l = s.to_light.cast<double>().normalized();
  const Eigen::Vector3d b = (l + Eigen::Vector3d(0, 0, 1)).normalized();
  const double flat = static_cast<double>(s.light) * l.z() + static_cast<double>(s.ambient);
  const double gain = static_cast<double>(s.exposure) / flat;
  const double light = s.light, ambient = s.ambient, specular = s.specular, shininess = s.shininess;

  march m;
  m.h = hp.data();
  m.w = w;
  m.hgt = hgt;
  const double lxy = std::hypot(l.x(), l.y());
  const bool shadows = s.shadows && lxy > 1e-9 && s.height_scale > 0;
  if (shadows) {
    m.dx = l.x() / lxy;
    m.dy = l.y() / lxy;
    m.elevation = std::atan2(l.z(), lxy);
    m.size = static_cast<double>(s.light_size) * std::numbers::pi / 180.0;
    m.tan_lo = std::tan(m.elevation - 0.5 * m.size);
    m.tan_hi = std::tan(m.elevation + 0.5 * m.size);
    for (std::size_t lv = 0; lv < levels; ++lv) {
      const std::size_t size = tile_sizes[lv], tx = (w + size - 1) / size, ty = (hgt + size - 1) / size;
      m.tiles_x[lv] = tx;
      std::vector<real>& tm = m.tile_max[lv];
      tm.assign(tx * ty, std::numeric_limits<real>::lowest());
      parallel_for_ranges(ty, 1, [&](std::size_t t0, std::size_t t1) {
        for (std::size_t j = t0; j < t1; ++j)
          for (std::size_t i = 0; i < tx; ++i) {
            real mx = std::numeric_limits<real>::lowest();
            for (std::size_t y = j * size; y <= std::min((j + 1) * size, hgt - 1); ++y)
              for (std::size_t x = i * size; x <= std::min((i + 1) * size, w - 1); ++x) mx = std::max(mx, hp[y * w + x]);
            tm[j * tx + i] = mx;
          }
      });
    }
    real gmax = std::numeric_limits<real>::lowest();
    for (const real t : m.tile_max[levels - 1]) gmax = std::max(gmax, t);
    m.global_max = gmax;
  }

  std::vector<real> out(3 * n);
  parallel_for_ranges(hgt, 4, [&](std::size_t y0, std::size_t y1) {
    for (std::size_t y = y0; y < y1; ++y) {
      const std::size_t ym = y > 0 ? y - 1 : y, yp = y + 1 < hgt ? y + 1 : y;
      for (std::size_t x = 0; x < w; ++x) {
        const std::size_t xm = x > 0 ? x - 1 : x, xp = x + 1 < w ? x + 1 : x;
        const std::size_t p = y * w + x;
        // Central differences (one-sided at the border), in height per pixel.
        const double gx =
            xp > xm ? (static_cast<double>(hp[y * w + xp]) - static_cast<double>(hp[y * w + xm])) / static_cast<double>(xp - xm) : 0.0;
        const double gy =
            yp > ym ? (static_cast<double>(hp[yp * w + x]) - static_cast<double>(hp[ym * w + x])) / static_cast<double>(yp - ym) : 0.0;
        const double inv = 1.0 / std::sqrt(gx * gx + gy * gy + 1.0);
        const double nx = -gx * inv, ny = -gy * inv, nz = inv;
        const double ndl = nx * l.x() + ny * l.y() + nz * l.z();
        double vis = 1.0;
        if (shadows && ndl > 0.0) vis = visibility(m, x, y);
        const double direct = ndl > 0.0 ? light * ndl * vis : 0.0;
        const double sky = ambient * 0.5 * (1.0 + nz);
        double spec = 0.0;
        const double g = in.gloss.empty() ? static_cast<double>(s.gloss) : static_cast<double>(in.gloss[p]);
        if (ndl > 0.0 && g > 0.0 && specular > 0.0) {
          const double ndb = nx * b.x() + ny * b.y() + nz * b.z();
          if (ndb > 0.0) spec = g * specular * light * vis * std::pow(ndb, shininess);
        }
        for (std::size_t c = 0; c < 3; ++c) {
          const double a = std::clamp(static_cast<double>(in.albedo[3 * p + c]), 0.0, 1.0);
          out[3 * p + c] = static_cast<real>(gain * (a * (direct + sky) + spec));
        }
      }
    }
  });
  return out;
}

image lit_image(const lit_input& in, const lit_settings& settings) {
  return to_image(lit_radiance(in, settings), in.width, in.height, settings.srgb);
}

// --- from particles and coarse maps -------------------------------------------------------------------------------

splat::map2 paint_thickness(const splat::particle_source& particles, const splat::plane_spec& plane, const splat::splat_settings& settings,
                            real edge) {
  validate::non_negative("paint_thickness edge", edge);
  splat::splat_settings st = settings;
  st.mode = splat::normalization::raw;
  const std::vector<real> ones(particles.positions.size(), real(1));
  splat::map2 t = splat::splat_to_plane(particles, splat::field_view::scalar(ones), plane, st);
  if (edge > 0) {
    const double e = static_cast<double>(edge);
    for (real& v : t.values()) {
      const double a = std::clamp((static_cast<double>(v) - 0.5 * e) / (0.5 * e), 0.0, 1.0);
      v = static_cast<real>(static_cast<double>(v) * a * a * (3.0 - 2.0 * a));
    }
  }
  return t;
}

splat::map2 top_field(const splat::particle_source& particles, const splat::field_view& field, const splat::map2& thickness, real depth,
                      const splat::splat_settings& settings) {
  particles.validate();
  validate::positive("top_field depth", depth);
  if (thickness.components() != 1)
    throw config_error("top_field thickness.components()", fmt::format("{}", thickness.components()), "1 (a thickness map)");
  const std::size_t n = particles.positions.size();
  const splat::plane_spec& ps = thickness.spec();
  const vec3 normal = ps.normal();
  const int w = thickness.width(), h = thickness.height();
  // The surface over a point of the plane, m above it: the thickness map, bilinear, clamped at the border.
  const auto surface = [&](double u, double v) {
    u = std::clamp(u, 0.0, static_cast<double>(w - 1));
    v = std::clamp(v, 0.0, static_cast<double>(h - 1));
    const int iu = std::min(static_cast<int>(u), std::max(w - 2, 0)), iv = std::min(static_cast<int>(v), std::max(h - 2, 0));
    const int iu1 = std::min(iu + 1, w - 1), iv1 = std::min(iv + 1, h - 1);
    const double fu = u - iu, fv = v - iv;
    const double a = thickness.at(iu, iv), b = thickness.at(iu1, iv), c = thickness.at(iu, iv1), d = thickness.at(iu1, iv1);
    return (a + (b - a) * fu) + ((c + (d - c) * fu) - (a + (b - a) * fu)) * fv;
  };
  // V_j w_j as the particle volume (masses = V_j w_j, densities = 1).
  std::vector<real> weighted(n), unit(n, real(1));
  const double inv_depth = 1.0 / static_cast<double>(depth), inv_cell = 1.0 / static_cast<double>(ps.spacing);
  for (std::size_t j = 0; j < n; ++j) {
    const double vol = particles.uniform_volume > 0
                           ? static_cast<double>(particles.uniform_volume)
                           : static_cast<double>(particles.masses[j]) / static_cast<double>(particles.densities[j]);
    const vec3 d = particles.positions[j] - ps.origin;
    if (!all_finite(d) || !(vol > 0)) continue;  // left out by the splat (non-finite) or weightless
    const double u = static_cast<double>(d.dot(ps.u_axis)) * inv_cell, v = static_cast<double>(d.dot(ps.v_axis)) * inv_cell;
    // Height above the plane, unsigned: the paint lies on one side of it, whichever way u x v points (a sheet's
    // u = +x, v = +z plane has its normal down, -y).
    const double below = std::max(0.0, surface(u, v) - std::abs(static_cast<double>(d.dot(normal))));
    weighted[j] = static_cast<real>(vol * std::exp(-below * inv_depth));
  }
  splat::particle_source src{particles.positions, weighted, unit, real(0), particles.skip};
  splat::splat_settings st = settings;
  st.mode = splat::normalization::shepard;
  st.min_weight = 0;
  return splat::splat_to_plane(src, field, ps, st);
}

std::vector<real> paint_surface(std::span<const real> sheet, std::span<const real> thickness) {
  if (sheet.size() != thickness.size())
    throw config_error("paint_surface thickness.size()", fmt::format("{}", thickness.size()),
                       fmt::format("sheet.size() = {}", sheet.size()));
  std::vector<real> out(sheet.size());
  for (std::size_t p = 0; p < out.size(); ++p) out[p] = std::max(sheet[p], thickness[p]);
  return out;
}

std::vector<real> resample_bilinear(std::span<const real> values, std::size_t width, std::size_t height, std::size_t components,
                                    std::size_t out_width, std::size_t out_height) {
  check_size("resample_bilinear width x height", width, height);
  check_size("resample_bilinear out_width x out_height", out_width, out_height);
  if (components == 0) throw config_error("resample_bilinear components", "0", "at least 1");
  if (values.size() != width * height * components)
    throw config_error("resample_bilinear values.size()", fmt::format("{}", values.size()),
                       fmt::format("width * height * components = {}", width * height * components));
  std::vector<real> out(out_width * out_height * components);
  const double sx = static_cast<double>(width) / static_cast<double>(out_width);
  const double sy = static_cast<double>(height) / static_cast<double>(out_height);
  parallel_for_ranges(out_height, 8, [&](std::size_t y0, std::size_t y1) {
    for (std::size_t y = y0; y < y1; ++y) {
      const double fy = std::clamp((static_cast<double>(y) + 0.5) * sy - 0.5, 0.0, static_cast<double>(height - 1));
      const auto iy = static_cast<std::size_t>(fy);
      const std::size_t iy1 = std::min(iy + 1, height - 1);
      const double ay = fy - static_cast<double>(iy);
      for (std::size_t x = 0; x < out_width; ++x) {
        const double fx = std::clamp((static_cast<double>(x) + 0.5) * sx - 0.5, 0.0, static_cast<double>(width - 1));
        const auto ix = static_cast<std::size_t>(fx);
        const std::size_t ix1 = std::min(ix + 1, width - 1);
        const double ax = fx - static_cast<double>(ix);
        for (std::size_t c = 0; c < components; ++c) {
          const auto at = [&](std::size_t i, std::size_t j) { return static_cast<double>(values[(j * width + i) * components + c]); };
          const double top = at(ix, iy) + (at(ix1, iy) - at(ix, iy)) * ax;
          const double bottom = at(ix, iy1) + (at(ix1, iy1) - at(ix, iy1)) * ax;
          out[(y * out_width + x) * components + c] = static_cast<real>(top + (bottom - top) * ay);
        }
      }
    }
  });
  return out;
}

}  // namespace render

PAINTSPH_NAMESPACE_END
