#pragma once
/// @file
/// PNG reading and writing through libpng.

#include <cstddef>
#include <filesystem>

#include "paintsph/core/image.hpp"
#include "paintsph/core/image_mask.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace io {

/// Writes an 8-bit RGBA PNG. Writes to a temporary sibling file renamed over `path` when complete (a failed write leaves a file already
/// there untouched) and creates missing parent folders. Throws io_error naming the path on failure.
void write_png(const std::filesystem::path& path, const image& img);

/// Largest image read_png() accepts, pixels (width times height; 2^28 pixels are 1 GiB of RGBA8). The header's
/// size is checked before any pixel memory is allocated.
inline constexpr std::size_t max_png_pixels = std::size_t{1} << 28;

/// Reads a PNG of any bit depth or colour type into 8-bit RGBA. Throws io_error naming the path when the
/// file is missing, is not a PNG, is corrupt, or its header claims more than max_png_pixels pixels.
[[nodiscard]] image read_png(const std::filesystem::path& path);

}  // namespace io

namespace shapes {

/// Particles from a PNG file. Throws io_error naming the path when the file is missing or is not a
/// (readable) PNG, config_error naming the path when the mask is empty or a setting is out of range.
[[nodiscard]] shape image_mask(const std::filesystem::path& png, const image_mask_settings& s);

}  // namespace shapes

PAINTSPH_NAMESPACE_END
