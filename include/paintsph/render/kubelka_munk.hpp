#pragma once
/// @file
/// Kubelka–Munk compositing of pigment layers over paper (Curtis et al. 1997, "Computer-generated
/// watercolor", section 5), in three colour channels (linear RGB).
///
/// A pigment has an absorption K and a scattering S per channel, per unit of layer thickness (the
/// thickness unit is whatever the amounts fed in are measured in: KM results depend on K x and S x only).
/// A layer of thickness x has reflectance R and transmittance T from the hyperbolic KM solution
///   a = 1 + K/S, b = sqrt(a^2 - 1), c = a sinh(bSx) + b cosh(bSx), R = sinh(bSx)/c, T = b/c,
/// and two layers (1 on top of 2) combine as R = R1 + T1^2 R2 / (1 - R1 R2), T = T1 T2 / (1 - R1 R2).
/// Mixed pigments in one layer: K and S are the concentration-weighted sums of the pigments' K and S.
/// The paper is the bottom layer: R = its reflectance, T = 0.

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "paintsph/core/image.hpp"
#include "paintsph/core/vec.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace render {

/// Three channel values (R, G, B), linear (not gamma-encoded).
using rgb = std::array<real, 3>;

/// A pigment's Kubelka–Munk coefficients.
struct km_pigment {
  std::string name;    ///< e.g. "ultramarine"
  rgb K{};             ///< absorption per unit thickness, per channel (>= 0)
  rgb S{};             ///< scattering per unit thickness, per channel (>= 0)
  std::string source;  ///< where the values come from ("Curtis et al. 1997, Fig. 5" or "derived from appearance")
};

/// Reflectance and transmittance of a layer, per channel, in [0, 1].
struct km_layer {
  rgb R{};                           ///< reflectance
  rgb T{real(1), real(1), real(1)};  ///< transmittance (an empty layer transmits everything)
};

/// One layer of thickness x (same unit as K, S are per) with coefficients K, S. Handles S = 0 (pure
/// absorber, T = exp(-Kx)), K = 0 and thick layers without overflow.
[[nodiscard]] km_layer km_layer_of(const rgb& K, const rgb& S, real thickness) noexcept;

/// Layer `top` over layer `bottom` (Curtis Eq. for compositing glazes).
[[nodiscard]] km_layer km_composite(const km_layer& top, const km_layer& bottom) noexcept;

/// Concentration-weighted K and S of a mix: K = sum_k w_k K_k, S = sum_k w_k S_k. Sizes must match.
void km_mix(std::span<const km_pigment> pigments, std::span<const real> weights, rgb& K, rgb& S);

/// Curtis et al.'s inversion: the pigment whose unit-thickness layer shows reflectance `over_white` on a
/// white (R = 1) background and `over_black` on a black (R = 0) one. Needs 0 < over_black < over_white < 1
/// per channel; throws config_error otherwise.
[[nodiscard]] km_pigment km_from_appearance(std::string name, const rgb& over_white, const rgb& over_black);

namespace pigments {
/// Every preset. Values are approximate: those marked "Curtis et al. 1997, Fig. 5" are the published
/// watercolour coefficients; the others were derived here with km_from_appearance from typical swatch
/// colours (unit layer over white and over black), chosen so that each channel follows the real pigment's
/// reflectance band (e.g. ultramarine reflects more green than red, which makes it mix green with yellow).
[[nodiscard]] std::span<const km_pigment> all();
/// The preset of that name (as listed by all(), e.g. "burnt sienna"); throws config_error if unknown.
[[nodiscard]] const km_pigment& by_name(std::string_view name);

/// Derived presets (approximate).
[[nodiscard]] const km_pigment& ultramarine();
[[nodiscard]] const km_pigment& cadmium_yellow();  ///< a mid cadmium yellow; Curtis's own is curtis_cadmium_yellow()
[[nodiscard]] const km_pigment& alizarin_crimson();
[[nodiscard]] const km_pigment& burnt_sienna();
[[nodiscard]] const km_pigment& ivory_black();
[[nodiscard]] const km_pigment& titanium_white();
[[nodiscard]] const km_pigment& phthalo_blue();
/// Curtis et al. 1997 presets (published values).
[[nodiscard]] const km_pigment& quinacridone_rose();
[[nodiscard]] const km_pigment& phthalo_green();
[[nodiscard]] const km_pigment& french_ultramarine();
[[nodiscard]] const km_pigment& hansa_yellow();
[[nodiscard]] const km_pigment& cerulean_blue();
[[nodiscard]] const km_pigment& curtis_cadmium_yellow();
}  // namespace pigments

/// How to render pigment maps.
struct km_settings {
  std::vector<km_pigment> pigments;               ///< one per map component, in component order (non-empty)
  rgb paper{real(0.92), real(0.90), real(0.85)};  ///< paper reflectance, linear, each in [0, 1]
  real thickness_scale = 1;                       ///< layer thickness per unit map amount (finite, >= 0)
  bool srgb = true;                               ///< encode the 8-bit image with the sRGB curve (else linear)

  /// Throws config_error naming the field, value and range.
  void validate() const;
};

/// Pigment layers to composite, top layer first. Each layer holds width * height pixels of K amounts
/// (pixel-major, row-major, row 0 = top image row): pixel (x, y) pigment k is at (y * width + x) * K + k.
/// A splat::map2 of K components is such a layer (map node (iu, iv) -> pixel (iu, iv)): pass its values().
/// Amount k times thickness_scale is the layer's thickness of pigment k.
struct km_input {
  std::size_t width = 0, height = 0;          ///< image size, pixels (>= 1)
  std::vector<std::span<const real>> layers;  ///< top first; each of size width * height * pigments.size()
  std::span<const real> paper_map;            ///< optional paper texture: empty, width*height scalars
                                              ///< multiplying the paper reflectance, or width*height*3
                                              ///< RGB reflectances (each in [0, 1])
};

/// Linear RGB reflectance of every pixel (width * height * 3 values, pixel-major). Throws config_error on
/// mismatched sizes, bad settings, or a non-finite layer amount or paper map value (naming the pixel).
[[nodiscard]] std::vector<real> kubelka_munk_reflectance(const km_input& in, const km_settings& settings);

/// The composite as an 8-bit RGBA image (alpha 255), sRGB-encoded unless settings.srgb is false.
[[nodiscard]] image kubelka_munk(const km_input& in, const km_settings& settings);

/// Encodes linear RGB reflectances (3 per pixel; clamped to [0, 1]) as an 8-bit image. Throws config_error on a
/// size other than 3 * width * height or a non-finite value (naming the pixel).
[[nodiscard]] image to_image(std::span<const real> rgb_pixels, std::size_t width, std::size_t height, bool srgb);

}  // namespace render

PAINTSPH_NAMESPACE_END
