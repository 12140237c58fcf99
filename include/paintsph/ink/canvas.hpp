#pragma once
/// @file
/// ink::canvas: a 2D sheet that ink particles near it stamp soft, textured dabs onto (the seed's
/// "ink transfer": each particle's position on the plane stamps a watercolour texture).
///
/// Ink model. Each pixel holds an ink amount (dimensionless optical density, float). A dab centred at
/// c (canvas pixels) adds to the pixel (px, py), whose centre is at distance d (pixels) from c,
///   ink_per_dab * falloff(d / R) * texture(px, py),   falloff(t) = (1 - t^2)^2 for t < 1, else 0,
/// with R = dab_radius / pixel_size and texture(px, py) = 1 - texture_strength * noise(px, py) in
/// [1 - texture_strength, 1] (deterministic two-octave value noise of the seed, fixed in canvas space
/// like paper grain). Amounts add, so layered dabs darken: the image shows transmittance exp(-ink),
/// colour = ink_colour + (paper - ink_colour) exp(-ink), i.e. the dabs' transmittances multiply
/// (Beer-Lambert). The ink array is exposed without copying (ink(), row-major, row 0 at the top).
///
/// Stamping is parallel over bands of rows (gather form: a band adds the dabs that reach it, in a fixed
/// order), so the canvas is bitwise identical for any thread count.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "paintsph/core/image.hpp"
#include "paintsph/core/vec.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace ink {

/// Canvas geometry and dab appearance.
struct canvas_settings {
  std::size_t width = 512;            ///< pixels, in [1, 16384]
  std::size_t height = 512;           ///< pixels, in [1, 16384]
  real pixel_size = real(1e-3);       ///< m per pixel, in [1e-7, 10]
  vec3 origin = vec3::Zero();         ///< world position of the outer corner of pixel (0, 0), m
  vec3 u_axis = vec3(1, 0, 0);        ///< unit direction of canvas columns (normalised)
  vec3 v_axis = vec3(0, 0, 1);        ///< unit direction of canvas rows, downwards in the image (normalised)
  real stamp_distance = real(3e-3);   ///< particles within this distance of the plane (either side) stamp, m, in [0, 10]
  real dab_radius = real(2e-3);       ///< dab radius, m, in [pixel_size / 2, 100 pixel_size]
  real ink_per_dab = real(0.05);      ///< ink added at the dab centre where texture = 1, dimensionless, in [0, 100]
  real texture_strength = real(0.6);  ///< depth of the noise texture, in [0, 1]; 0 = smooth dabs
  real texture_scale = real(4e-3);    ///< feature size of the texture noise, m, in [pixel_size, 1e3]
  std::uint32_t seed = 1;             ///< noise seed
  /// Throws config_error when out of range.
  void validate() const;
};

/// A canvas of ink amounts.
class canvas {
 public:
  /// Validates the settings and makes a blank (ink-free) canvas.
  explicit canvas(const canvas_settings& s);

  /// Stamps one dab for every position within stamp_distance of the plane; returns how many dabs.
  std::size_t stamp(std::span<const vec3> positions);
  /// Adds one dab centred at canvas pixel coordinates (cx, cy) (pixel (px, py) has its centre at
  /// (px + 1/2, py + 1/2)), with its amount scaled by `scale` (finite, >= 0). Throws config_error, leaving the
  /// canvas unchanged, on a non-finite centre ("canvas.dab.centre") or scale ("canvas.dab.scale").
  void dab(real cx, real cy, real scale = 1);
  /// Canvas pixel coordinates (column, row) of a world position projected onto the plane.
  [[nodiscard]] vec2 to_canvas(const vec3& p) const noexcept;
  /// Signed distance of p from the canvas plane along u_axis x v_axis, m.
  [[nodiscard]] real plane_distance(const vec3& p) const noexcept;

  /// Ink amount of every pixel, row-major (width() per row), zero copy; valid while the canvas lives.
  [[nodiscard]] std::span<const float> ink() const noexcept { return ink_; }
  [[nodiscard]] std::span<float> ink() noexcept { return ink_; }  ///< writable view
  /// Ink at pixel (px, py).
  [[nodiscard]] float at(std::size_t px, std::size_t py) const noexcept { return ink_[py * w_ + px]; }
  /// Texture factor of pixel (px, py), in [1 - texture_strength, 1].
  [[nodiscard]] float texture(std::size_t px, std::size_t py) const noexcept { return tex_[py * w_ + px]; }
  /// The falloff of the dab profile at distance t = d / R (dimensionless), in [0, 1].
  [[nodiscard]] static float falloff(float t) noexcept {
    if (!(t < 1.0f)) return 0.0f;
    const float s = 1.0f - t * t;
    return s * s;
  }
  /// Width in pixels.
  [[nodiscard]] std::size_t width() const noexcept { return w_; }
  /// Height in pixels.
  [[nodiscard]] std::size_t height() const noexcept { return h_; }
  /// Settings in force (axes normalised).
  [[nodiscard]] const canvas_settings& settings() const noexcept { return s_; }
  /// Dab radius in pixels.
  [[nodiscard]] float dab_radius_pixels() const noexcept { return radius_px_; }
  /// Sum of all ink amounts (double accumulation).
  [[nodiscard]] double total_ink() const noexcept;
  /// Removes all ink.
  void clear() noexcept;
  /// The painting: colour = ink_colour + (paper - ink_colour) exp(-ink), per channel.
  [[nodiscard]] image to_image(rgba8 paper = {248, 244, 232, 255}, rgba8 ink_colour = {16, 16, 24, 255}) const;

 private:
  struct dab_t {
    float cx, cy, amount;
  };
  void rasterise(const dab_t& d, std::size_t row_begin, std::size_t row_end);
  void stamp_dabs();

  canvas_settings s_;
  std::size_t w_ = 0, h_ = 0, band_ = 16;
  float radius_px_ = 1;
  vec3 normal_ = vec3(0, 1, 0);
  std::vector<float> ink_, tex_;
  std::vector<dab_t> dabs_, sorted_;
  std::vector<std::uint32_t> bin_start_;
};

/// Writes the painting (canvas::to_image) as an 8-bit RGBA PNG. Throws io_error naming the path.
void write_png(const std::filesystem::path& path, const canvas& c, rgba8 paper = {248, 244, 232, 255},
               rgba8 ink_colour = {16, 16, 24, 255});

}  // namespace ink

PAINTSPH_NAMESPACE_END
