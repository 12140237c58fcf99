#pragma once
/// @file
/// PNG reading and writing through libpng.

#include <filesystem>

#include "paintsph/core/image.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace io {

/// Writes an 8-bit RGBA PNG. Creates missing parent folders. Throws io_error naming the path on failure.
void write_png(const std::filesystem::path& path, const image& img);

/// Reads a PNG of any bit depth or colour type into 8-bit RGBA. Throws io_error naming the path when the
/// file is missing, is not a PNG, or is corrupt.
[[nodiscard]] image read_png(const std::filesystem::path& path);

}  // namespace io

PAINTSPH_NAMESPACE_END
