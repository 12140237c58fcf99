#pragma once
/// @file
/// A lit view of a painting from above: paint standing on the sheet with relief, light, cast shadows and gloss,
/// and the sheet's own grain (procedural cold-press paper or woven canvas). A height-field ray caster: every
/// pixel is one column of the surface, seen straight down (orthographic), so the camera ray of a pixel hits the
/// surface at that pixel and only the light ray needs marching.
///
/// Image axes (every span here is row-major, row 0 = top image row, as km_input and splat::map2): x = +column
/// (right), y = +row (down the image), z = height, up out of the sheet toward the viewer. A splat::map2 over a
/// horizontal sheet with u = +x and v = +z world (scenes::painting_view) is such an image seen from above.
///
/// Shading of pixel p, with h the surface height times height_scale, n = normalize(-dh/dx, -dh/dy, 1) (central
/// differences; one-sided at the border), l the unit vector toward the light, v = (0, 0, 1) toward the viewer,
/// b = normalize(l + v) the half-vector, vis in [0, 1] the light's visibility (shadows) and g the gloss weight:
///   radiance = exposure * (albedo * (light * max(0, n.l) * vis + ambient * (1 + n_z) / 2)
///                          + g * specular * light * vis * max(0, n.b)^shininess [n.l > 0]) / (light * l_z + ambient)
/// The divisor is the response of a flat, matte, unshadowed pixel: such a pixel renders exactly at its albedo (times
/// exposure), so a lit image of a flat painting is its Kubelka–Munk image, and relief only adds light and shade.
/// The highlight is white (a dielectric binder's reflection) and Blinn–Phong without Fresnel: seen from straight
/// above with the light above 20 degrees elevation, Schlick's factor (1 - b.v)^5 stays below 2e-4, so the Fresnel
/// reflectance stays within 0.5% of its value at normal incidence.
///
/// Shadows: the light ray is marched from every pixel toward the light over the bilinearly interpolated height
/// field, one pixel per step, keeping the steepest elevation angle `horizon` of the surface seen along it. The
/// light is a source of angular diameter light_size at elevation e: vis = clamp((e - horizon) / light_size + 1/2,
/// 0, 1) (a linear penumbra; light_size = 0: vis = 1 while the horizon is below e, else 0). The march skips whole
/// 64 x 64 and 8 x 8 pixel tiles whose maximum height cannot change vis, stops once the image's maximum cannot, or
/// at the image border: outside the image there is nothing.
///
/// Deterministic: every pixel is computed on its own from the inputs, in parallel over rows
/// (parallel_for_ranges), so the image is bitwise identical for any thread count.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "paintsph/core/image.hpp"
#include "paintsph/core/vec.hpp"
#include "paintsph/render/kubelka_munk.hpp"
#include "paintsph/splat/grid.hpp"
#include "paintsph/splat/splatter.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace render {

// --- the sheet ----------------------------------------------------------------------------------------------------

/// Which sheet paper_texture() makes.
enum class paper_kind {
  cold_press,  ///< watercolor paper: fractal value noise, rounded bumps of about grain_size
  canvas,      ///< plain-weave canvas: warp and weft threads of pitch grain_size passing over and under each other
};

/// How to make a sheet texture. Every length is in metres.
struct paper_settings {
  std::size_t width = 0, height = 0;  ///< texture size, pixels (each >= 1; width * height <= 2^28)
  real pixel_size = 0;                ///< edge of one pixel on the sheet, m (finite, > 0)
  paper_kind kind = paper_kind::cold_press;
  real relief = real(40e-6);  ///< height range of the texture, m (finite, in [0, 0.01]): heights lie in [0, relief]
  /// Cold press: wavelength of the coarsest noise octave, m. Canvas: thread pitch (centre to centre), m.
  /// Finite, >= 2 * pixel_size. (Real sheets: cold-press grain about 0.5-1.5 mm; cotton duck canvas 0.5-1 mm per
  /// thread.)
  real grain_size = real(0.8e-3);
  int octaves = 4;             ///< cold press: noise octaves, each half the wavelength of the one before, in [1, 12]
  real roughness = real(0.5);  ///< cold press: amplitude ratio of consecutive octaves; canvas: amplitude of the fibre and
                               ///< thread-thickness noise as a fraction of relief. In [0, 1].
  rgb albedo{real(0.92), real(0.90), real(0.85)};  ///< mean reflectance of the sheet, linear RGB, each in [0, 1]
  /// Relative darkening of the sheet's albedo from its peaks (none) to its deepest valleys (albedo * (1 - this)),
  /// in [0, 1]: dirt and fibres in the hollows of paper, the gaps of a weave.
  real albedo_variation = real(0.04);
  std::uint64_t seed = 1;  ///< noise seed; equal settings give bitwise equal textures

  /// Throws config_error naming the field ("paper_settings.relief", ...), the value and the valid range.
  void validate() const;
};

/// A sheet texture: plain row-major arrays, so that a height texture from elsewhere (the physics' paper) can be
/// used instead.
struct paper_surface {
  std::size_t width = 0, height = 0;  ///< pixels
  std::vector<real> heights;          ///< surface height above the sheet's base plane, m, width * height values
  std::vector<real> albedo;           ///< linear RGB reflectance, 3 per pixel (pass as km_input::paper_map to put paint on it)
};

/// The sheet texture of `settings` (see paper_kind). Deterministic for a seed, on any thread count. Throws
/// config_error on bad settings.
[[nodiscard]] paper_surface paper_texture(const paper_settings& settings);

// --- the lit renderer ---------------------------------------------------------------------------------------------

/// How to light and render the surface (see the file comment for the shading formula). The defaults are a
/// gallery light from the upper left at 40 degrees elevation.
struct lit_settings {
  real pixel_size = 0;  ///< edge of one pixel on the sheet, m (finite, > 0): turns heights into slopes
  /// Direction toward the light in image axes (x right, y down the image, z up toward the viewer); any length
  /// (finite, z > 0: the light is above the sheet). Its elevation atan(z / |(x, y)|) must exceed light_size / 2.
  vec3 to_light = vec3(-1, -1, real(1.2));
  real light = 1;             ///< directional light, relative (finite, >= 0; light + ambient > 0)
  real ambient = real(0.35);  ///< sky light, relative to `light` (finite, >= 0)
  real specular = real(0.6);  ///< highlight strength at gloss 1, relative to `light` (finite, >= 0)
  real shininess = 60;        ///< Blinn–Phong exponent (finite, in [1, 10^4]): larger = smaller, sharper highlights
  real gloss = 0;             ///< gloss weight of every pixel when lit_input::gloss is empty, in [0, 1]
  real height_scale = 1;      ///< relief exaggeration: heights are multiplied by this for normals and shadows
                              ///< (finite, >= 0; 0 = flat, the Kubelka–Munk image)
  bool shadows = true;        ///< march toward the light for cast shadows (false: vis = 1 everywhere)
  real light_size = 3;        ///< angular diameter of the light, degrees (finite, in [0, 60]); 0 = hard shadows
  real exposure = 1;          ///< multiplies the radiance (finite, > 0)
  bool srgb = true;           ///< lit_image(): encode with the sRGB curve (else linear)

  /// Throws config_error naming the field ("lit_settings.to_light", ...), the value and the valid range.
  void validate() const;
};

/// The surface to render: width x height pixels, row-major (row 0 = top). Spans are read during the call only.
struct lit_input {
  std::size_t width = 0, height = 0;  ///< pixels (each >= 1)
  std::span<const real> heights;      ///< surface height, m, width * height finite values: the sheet's texture plus
                                      ///< the paint's thickness (paint_thickness())
  std::span<const real> albedo;       ///< linear RGB reflectance, 3 * width * height finite values (clamped to [0, 1]):
                                      ///< kubelka_munk_reflectance() of the pigment over the sheet's albedo
  std::span<const real> gloss;        ///< optional: empty (lit_settings::gloss everywhere) or width * height values in
                                      ///< [0, 1]: 0 a matte dry stain, 1 wet or thick glossy paint
};

/// Linear RGB radiance of every pixel (3 * width * height values, pixel-major, not clamped: highlights may exceed
/// 1). Throws config_error on bad settings, mismatched sizes or a bad value (naming the pixel).
[[nodiscard]] std::vector<real> lit_radiance(const lit_input& in, const lit_settings& settings);

/// lit_radiance() as an 8-bit image (to_image(): clamped to [0, 1], sRGB-encoded unless settings.srgb is false).
[[nodiscard]] image lit_image(const lit_input& in, const lit_settings& settings);

// --- from particles and coarse maps -------------------------------------------------------------------------------

/// The paint's thickness over a plane, m: the liquid volume per area, sum_j V_j W2(x - x_j) (splat_to_plane with
/// raw sums of the field 1, so V_j = m_j / rho_j, or particles.uniform_volume). settings.mode is ignored (always
/// raw); support, kernel and plane_distance apply as in splat_to_plane. Lay `plane` out on the image's pixels
/// (spacing = the pixel size) and the result's values() is lit_input's paint part, pixel (iu, iv) = node (iu, iv).
///
/// `edge` (m, finite, >= 0): the kernel's tail spreads a thin film about one support radius past the last particle,
/// which would print as a halo around every stroke. With edge > 0 the thickness is faded out below it: multiplied by
/// smoothstep over [edge / 2, edge], so the paint ends at a contact line where its thickness is about `edge` (half a
/// particle spacing puts it where a one-particle layer's volume ends). 0 keeps the raw splat. Throws config_error as
/// splat_to_plane does, or on a bad edge.
[[nodiscard]] splat::map2 paint_thickness(const splat::particle_source& particles, const splat::plane_spec& plane,
                                          const splat::splat_settings& settings, real edge = 0);

/// What is seen from above on opaque paint: the concentrations (or any field) of the paint near its top surface
/// rather than the mean over the whole column. Each particle j is weighted by exp(-d_j / depth), where d_j >= 0 is
/// its depth below the surface above it (`thickness` at its projection, bilinear, less its distance from the plane:
/// the paint lies on one side of the plane, whichever way u x v points), and the field is
/// Shepard-normalised: f(x) = sum_j V_j w_j f_j W2 / sum_j V_j w_j W2 (0 where no particle reaches). `thickness` is
/// a one-component map over the plane to splat onto (e.g. paint_thickness()); the result has its layout and
/// field.components values per node. depth: m, finite, > 0 (about a particle spacing: the top layer dominates).
/// settings: support, kernel and plane_distance as in splat_to_plane (mode and min_weight are set here). Throws
/// config_error on bad settings or mismatched sizes.
[[nodiscard]] splat::map2 top_field(const splat::particle_source& particles, const splat::field_view& field, const splat::map2& thickness,
                                    real depth, const splat::splat_settings& settings);

/// The surface of paint of thickness `thickness` (m, per pixel) laid on a sheet of texture heights `sheet` (m, >= 0
/// above the sheet's base plane): max(sheet, thickness). The paint fills the sheet's hollows first and its level is
/// measured from the base plane, so a thin stain sits in the valleys of the grain and a thick layer (thicker than
/// the relief) is smooth, hiding the texture; the paint volume is over-counted by at most the texture's mean height
/// per area (tens of micrometres for paper and canvas). Non-positive thickness leaves the sheet bare. Throws
/// config_error when the sizes differ.
[[nodiscard]] std::vector<real> paint_surface(std::span<const real> sheet, std::span<const real> thickness);

/// Bilinear resampling of a width x height map of `components` values per pixel (pixel-major, row-major) to
/// out_width x out_height pixels, pixel centres aligned (pixel i of n covers [i, i + 1) / n of the extent; the
/// border is clamped). For enlarging a coarse pigment or height map to the render size. Throws config_error on a
/// zero size or a span size other than width * height * components.
[[nodiscard]] std::vector<real> resample_bilinear(std::span<const real> values, std::size_t width, std::size_t height,
                                                  std::size_t components, std::size_t out_width, std::size_t out_height);

}  // namespace render

PAINTSPH_NAMESPACE_END
