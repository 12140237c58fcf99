#include "paintsph/ink/canvas.hpp"

#include "paintsph/core/parallel.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "paintsph/core/error.hpp"
#include "paintsph/core/validate.hpp"
#include "paintsph/io/png.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace ink {

namespace {
// A 32-bit integer hash (lowbias32) of a lattice point and the seed, mapped to [0, 1].
float lattice_value(std::int64_t x, std::int64_t y, std::uint32_t seed) noexcept {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 0x8da6b343u ^ static_cast<std::uint32_t>(y) * 0xd8163841u ^ seed * 0xcb1ab31fu;
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return static_cast<float>(h >> 8) * (1.0f / 16777216.0f);
}

// Smoothly interpolated value noise at (x, y) in lattice units, in [0, 1].
float value_noise(float x, float y, std::uint32_t seed) noexcept {
  const float fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  float tx = x - fx, ty = y - fy;
  tx = tx * tx * (3.0f - 2.0f * tx);
  ty = ty * ty * (3.0f - 2.0f * ty);
  const float a = lattice_value(ix, iy, seed), b = lattice_value(ix + 1, iy, seed);
  const float c = lattice_value(ix, iy + 1, seed), d = lattice_value(ix + 1, iy + 1, seed);
  return (a + (b - a) * tx) + ((c + (d - c) * tx) - (a + (b - a) * tx)) * ty;
}

void check_axis(const char* field, const vec3& a) {
  validate::finite(field, a);
  if (!(a.norm() > real(1e-6))) throw config_error(field, "a zero vector", "a non-zero direction");
}
}  // namespace

void canvas_settings::validate() const {
  validate::in_range("canvas.width", width, std::size_t{1}, std::size_t{16384});
  validate::in_range("canvas.height", height, std::size_t{1}, std::size_t{16384});
  validate::in_range("canvas.pixel_size", pixel_size, real(1e-7), real(10));
  validate::finite("canvas.origin", origin);
  check_axis("canvas.u_axis", u_axis);
  check_axis("canvas.v_axis", v_axis);
  if (!(u_axis.normalized().cross(v_axis.normalized()).norm() > real(1e-3)))
    throw config_error("canvas.v_axis", "parallel to u_axis", "a direction not parallel to u_axis");
  validate::in_range("canvas.stamp_distance", stamp_distance, real(0), real(10));
  validate::in_range("canvas.dab_radius", dab_radius, pixel_size / 2, real(100) * pixel_size);
  validate::in_range("canvas.ink_per_dab", ink_per_dab, real(0), real(100));
  validate::in_range("canvas.texture_strength", texture_strength, real(0), real(1));
  validate::in_range("canvas.texture_scale", texture_scale, pixel_size, real(1e3));
}

canvas::canvas(const canvas_settings& s) : s_(s) {
  s_.validate();
  s_.u_axis.normalize();
  s_.v_axis.normalize();
  normal_ = s_.u_axis.cross(s_.v_axis).normalized();
  w_ = s_.width;
  h_ = s_.height;
  radius_px_ = static_cast<float>(s_.dab_radius / s_.pixel_size);
  band_ = std::max<std::size_t>(16, static_cast<std::size_t>(std::ceil(radius_px_)) + 1);
  ink_.assign(w_ * h_, 0.0f);
  tex_.resize(w_ * h_);
  const float cell = static_cast<float>(s_.texture_scale / s_.pixel_size);  // noise lattice cell, pixels
  const float strength = static_cast<float>(s_.texture_strength);
  for (std::size_t y = 0; y < h_; ++y)
    for (std::size_t x = 0; x < w_; ++x) {
      const float u = (static_cast<float>(x) + 0.5f) / cell, v = (static_cast<float>(y) + 0.5f) / cell;
      const float n = 0.65f * value_noise(u, v, s_.seed) + 0.35f * value_noise(2.0f * u + 17.0f, 2.0f * v + 31.0f, s_.seed + 1u);
      tex_[y * w_ + x] = 1.0f - strength * n;
    }
}

vec2 canvas::to_canvas(const vec3& p) const noexcept {
  const vec3 d = p - s_.origin;
  return vec2(d.dot(s_.u_axis), d.dot(s_.v_axis)) / s_.pixel_size;
}

real canvas::plane_distance(const vec3& p) const noexcept { return (p - s_.origin).dot(normal_); }

void canvas::rasterise(const dab_t& d, std::size_t row_begin, std::size_t row_end) {
  const float r = radius_px_;
  const float inv_r = 1.0f / r;
  const float y0 = std::max(static_cast<float>(row_begin), std::floor(d.cy - r));
  const float y1 = std::min(static_cast<float>(row_end) - 1.0f, std::ceil(d.cy + r));
  const float x0 = std::max(0.0f, std::floor(d.cx - r));
  const float x1 = std::min(static_cast<float>(w_) - 1.0f, std::ceil(d.cx + r));
  if (y0 > y1 || x0 > x1) return;
  for (auto y = static_cast<std::size_t>(y0); y <= static_cast<std::size_t>(y1); ++y) {
    const float dy = (static_cast<float>(y) + 0.5f - d.cy) * inv_r;
    float* row = ink_.data() + y * w_;
    const float* trow = tex_.data() + y * w_;
    for (auto x = static_cast<std::size_t>(x0); x <= static_cast<std::size_t>(x1); ++x) {
      const float dx = (static_cast<float>(x) + 0.5f - d.cx) * inv_r;
      const float t2 = dx * dx + dy * dy;
      if (t2 >= 1.0f) continue;
      const float s = 1.0f - t2;
      row[x] += d.amount * s * s * trow[x];
    }
  }
}

void canvas::dab(real cx, real cy, real scale) {
  validate::non_negative("canvas.dab.scale", scale);
  if (!(std::isfinite(cx) && std::isfinite(cy)))
    throw config_error("canvas.dab.centre", fmt::format("({}, {})", cx, cy), "finite pixel coordinates");
  dabs_.clear();
  if (scale == 0) return;
  dabs_.push_back({static_cast<float>(cx), static_cast<float>(cy), static_cast<float>(s_.ink_per_dab * scale)});
  stamp_dabs();
}

std::size_t canvas::stamp(std::span<const vec3> positions) {
  dabs_.clear();
  const float amount = static_cast<float>(s_.ink_per_dab);
  for (const vec3& p : positions) {
    if (!all_finite(p)) continue;
    if (!(std::abs(plane_distance(p)) <= s_.stamp_distance)) continue;
    const vec2 c = to_canvas(p);
    dabs_.push_back({static_cast<float>(c.x()), static_cast<float>(c.y()), amount});
  }
  stamp_dabs();
  return dabs_.size();
}

void canvas::stamp_dabs() {
  // Keep the dabs that reach the canvas; bin them by the band of rows their centre is in (stable).
  const float r = radius_px_;
  const std::size_t bands = (h_ + band_ - 1) / band_;
  auto band_of = [&](float cy) {
    const float b = std::floor(cy / static_cast<float>(band_));
    return b < 0.0f ? std::size_t{0} : std::min(bands - 1, static_cast<std::size_t>(b));
  };
  std::erase_if(dabs_, [&](const dab_t& d) {
    return d.cx + r < 0.0f || d.cx - r > static_cast<float>(w_) || d.cy + r < 0.0f || d.cy - r > static_cast<float>(h_);
  });
  if (dabs_.empty()) return;
  bin_start_.assign(bands + 1, 0);
  for (const dab_t& d : dabs_) ++bin_start_[band_of(d.cy) + 1];
  for (std::size_t b = 0; b < bands; ++b) bin_start_[b + 1] += bin_start_[b];
  sorted_.resize(dabs_.size());
  {
    std::vector<std::uint32_t> fill(bin_start_.begin(), bin_start_.end() - 1);
    for (const dab_t& d : dabs_) sorted_[fill[band_of(d.cy)]++] = d;
  }
  // Each band adds the dabs of its own bin and its two neighbours (a dab reaches at most R <= band rows).
  parallel_for_ranges(bands, 1, [&](std::size_t range_begin, std::size_t range_end) {
    for (std::size_t b = range_begin; b != range_end; ++b) {
      const std::size_t row_begin = b * band_, row_end = std::min(h_, row_begin + band_);
      const std::size_t src0 = b > 0 ? b - 1 : 0, src1 = std::min(bands - 1, b + 1);
      for (std::size_t src = src0; src <= src1; ++src)
        for (std::uint32_t k = bin_start_[src]; k < bin_start_[src + 1]; ++k) rasterise(sorted_[k], row_begin, row_end);
    }
  });
}

double canvas::total_ink() const noexcept {
  double s = 0;
  for (const float v : ink_) s += static_cast<double>(v);
  return s;
}

void canvas::clear() noexcept { std::fill(ink_.begin(), ink_.end(), 0.0f); }

image canvas::to_image(rgba8 paper, rgba8 ink_colour) const {
  image img(w_, h_);
  const auto px = img.pixels();
  for (std::size_t i = 0; i < ink_.size(); ++i) {
    const float t = std::exp(-std::max(0.0f, ink_[i]));
    auto mix = [t](std::uint8_t p, std::uint8_t c) {
      const float v = static_cast<float>(c) + (static_cast<float>(p) - static_cast<float>(c)) * t;
      return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
    };
    px[i] = {mix(paper.r, ink_colour.r), mix(paper.g, ink_colour.g), mix(paper.b, ink_colour.b), 255};
  }
  return img;
}

void write_png(const std::filesystem::path& path, const canvas& c, rgba8 paper, rgba8 ink_colour) {
  io::write_png(path, c.to_image(paper, ink_colour));
}

}  // namespace ink

PAINTSPH_NAMESPACE_END
