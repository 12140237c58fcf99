#include "paintsph/core/image_mask.hpp"

#include <fmt/format.h>

#include "paintsph/core/error.hpp"
#include "paintsph/core/validate.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace shapes {

namespace {
real ink_value(const rgba8& p, mask_channel c) noexcept {
  const real a = static_cast<real>(p.a) / real(255);
  if (c == mask_channel::alpha) return a;
  const real lum =
      (real(0.2126) * static_cast<real>(p.r) + real(0.7152) * static_cast<real>(p.g) + real(0.0722) * static_cast<real>(p.b)) / real(255);
  return (real(1) - lum) * a;
}

void check_axis(const char* field, const vec3& a) {
  validate::finite(field, a);
  if (!(a.norm() > real(1e-6))) throw config_error(field, "a zero vector", "a non-zero direction");
}
}  // namespace

void image_mask_settings::validate() const {
  validate::in_range("image_mask.threshold", threshold, real(0), real(0.999999));
  validate::in_range("image_mask.layers", layers, std::size_t{1}, std::size_t{1024});
  validate::in_range("image_mask.pixel_size", pixel_size, real(1e-7), real(10));
  validate::in_range("image_mask.layer_spacing", layer_spacing, real(0), real(10));
  validate::finite("image_mask.origin", origin);
  check_axis("image_mask.u_axis", u_axis);
  check_axis("image_mask.v_axis", v_axis);
  check_axis("image_mask.normal", normal);
}

std::size_t image_mask_count(const image& img, const image_mask_settings& s) {
  std::size_t c = 0;
  for (const rgba8& p : img.pixels()) c += ink_value(p, s.channel) > s.threshold ? 1 : 0;
  return c;
}

shape image_mask(const image& img, const image_mask_settings& s, const std::string& name) {
  s.validate();
  const std::size_t count = image_mask_count(img, s);
  if (count == 0)
    throw config_error(name + ".threshold",
                       fmt::format("{} (no pixel of the {}x{} image is above it)", s.threshold, img.width(), img.height()),
                       "a threshold below the ink value of at least one pixel (an image with some ink)");
  if (static_cast<double>(count) * static_cast<double>(s.layers) > static_cast<double>(max_points))
    throw config_error(name + ".layers",
                       fmt::format("{} ({} ink pixels of the {}x{} image, {} points)", s.layers, count, img.width(), img.height(),
                                   static_cast<double>(count) * static_cast<double>(s.layers)),
                       fmt::format("at most shapes::max_points = {} points (ink pixels times layers)", max_points));
  const vec3 u = s.u_axis.normalized(), v = s.v_axis.normalized(), nn = s.normal.normalized();
  const real ls = s.layer_spacing > 0 ? s.layer_spacing : s.pixel_size;
  std::vector<vec3> pts;
  pts.reserve(count * s.layers);
  for (std::size_t l = 0; l < s.layers; ++l)
    for (std::size_t y = 0; y < img.height(); ++y)
      for (std::size_t x = 0; x < img.width(); ++x) {
        if (!(ink_value(img.at(x, y), s.channel) > s.threshold)) continue;
        pts.push_back(s.origin + ((static_cast<real>(x) + real(0.5)) * s.pixel_size) * u +
                      ((static_cast<real>(y) + real(0.5)) * s.pixel_size) * v + ((static_cast<real>(l) + real(0.5)) * ls) * nn);
      }
  return points(std::move(pts), name);
}

}  // namespace shapes

PAINTSPH_NAMESPACE_END
