#pragma once
/// @file
/// A minimal 8-bit RGBA image that renderers read without copying.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "paintsph/config.hpp"

PAINTSPH_NAMESPACE_BEGIN

/// One 8-bit RGBA pixel.
struct rgba8 {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;  ///< channels, 0..255
  friend bool operator==(const rgba8&, const rgba8&) = default;
};

/// Row-major RGBA image; row 0 is the top row.
class image {
 public:
  image() = default;
  /// A width x height image filled with `fill`.
  image(std::size_t width, std::size_t height, rgba8 fill = {}) : w_(width), h_(height), px_(width * height, fill) {}

  /// Width in pixels.
  [[nodiscard]] std::size_t width() const noexcept { return w_; }
  /// Height in pixels.
  [[nodiscard]] std::size_t height() const noexcept { return h_; }
  /// Pixel at column x, row y (no bounds check).
  [[nodiscard]] rgba8& at(std::size_t x, std::size_t y) noexcept { return px_[y * w_ + x]; }
  [[nodiscard]] const rgba8& at(std::size_t x, std::size_t y) const noexcept { return px_[y * w_ + x]; }  ///< read-only
  /// All pixels, row-major, zero copy.
  [[nodiscard]] std::span<rgba8> pixels() noexcept { return px_; }
  [[nodiscard]] std::span<const rgba8> pixels() const noexcept { return px_; }  ///< read-only view

 private:
  std::size_t w_ = 0, h_ = 0;
  std::vector<rgba8> px_;
};

/// Maps t in [0, 1] to a perceptually ordered colour (a compact viridis-like ramp); t is clamped.
rgba8 colormap(double t) noexcept;

PAINTSPH_NAMESPACE_END
