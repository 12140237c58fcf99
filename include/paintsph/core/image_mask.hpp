#pragma once
/// @file
/// shapes::image_mask: seeds fluid particles from a thresholded image (the ink-painting seed: a
/// brush stroke or glyph becomes a sheet of ink particles on the canvas plane).
///
/// Every pixel whose ink value is above the threshold gives one particle per layer. The image lies on
/// the plane through `origin` spanned by `u_axis` (image columns, left to right) and `v_axis` (image
/// rows, top to bottom); layers stack along `normal`. Pixel (px, py), layer l sits at
///   origin + (px + 1/2) pixel_size u_axis + (py + 1/2) pixel_size v_axis + (l + 1/2) layer_spacing normal.
/// The defaults put the image on the x-z plane (y up), as the seed program does. Use pixel_size equal to
/// the simulation spacing so the particles form a lattice of that spacing.

#include <cstddef>

#include "paintsph/core/image.hpp"
#include "paintsph/core/shapes.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace shapes {

/// Which channel the threshold applies to.
enum class mask_channel {
  darkness,  ///< ink = (1 - luminance) * alpha, luminance = Rec. 709 weights of r, g, b: dark pixels are ink
  alpha,     ///< ink = alpha: opaque pixels are ink
};

/// How an image becomes particles.
struct image_mask_settings {
  mask_channel channel = mask_channel::darkness;  ///< which value is thresholded
  real threshold = real(0.5);                     ///< a pixel seeds particles when its ink value (in [0, 1]) is > threshold, in [0, 1)
  std::size_t layers = 2;                         ///< particles per selected pixel, stacked along the normal, in [1, 1024]
  real pixel_size = real(1e-3);                   ///< m per pixel, in [1e-7, 10]
  real layer_spacing = 0;                         ///< distance between layers, m, in [0, 10]; 0 = pixel_size
  vec3 origin = vec3::Zero();                     ///< corner of the image (pixel (0, 0)'s outer corner) on the plane, m
  vec3 u_axis = vec3(1, 0, 0);                    ///< unit direction of image columns (+x in the image)
  vec3 v_axis = vec3(0, 0, 1);                    ///< unit direction of image rows (down in the image)
  vec3 normal = vec3(0, 1, 0);                    ///< unit direction in which layers stack
  /// Throws config_error when out of range (axes must be finite and non-zero; they are normalised).
  void validate() const;
};

/// Number of pixels of `img` whose ink value is above the threshold.
[[nodiscard]] std::size_t image_mask_count(const image& img, const image_mask_settings& s);

/// Particles from an image in memory (a PNG file: io/png.hpp, in the paintsph::output library); `name` labels errors. Throws config_error
/// for bad settings, when no pixel is above the threshold (empty mask), or when ink pixels times layers exceeds shapes::max_points.
[[nodiscard]] shape image_mask(const image& img, const image_mask_settings& s, const std::string& name = "image_mask");

}  // namespace shapes

PAINTSPH_NAMESPACE_END
