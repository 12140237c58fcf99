#pragma once
/// @file
/// Wavefront OBJ for triangle meshes: `v`, `vn` and `f a//a b//b c//c` (1-based), and a reader.

#include <filesystem>

#include "paintsph/render/mesh.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace io {

/// Writes positions, normals (when mesh.normals is filled) and faces, with enough digits to read back
/// the exact same values. Writes to a temporary sibling file renamed over `path` when complete (a failed write leaves a file already there
/// untouched) and creates missing parent folders; throws io_error naming the path on failure.
void write_obj(const std::filesystem::path& path, const render::triangle_mesh& mesh);

/// Reads `v`, `vn` and `f` lines (forms a, a/t, a//n, a/t/n; negative indices count from the end;
/// polygons are fan-triangulated; other lines are ignored). Normals are kept when every vertex has
/// exactly one normal given by index (as write_obj writes them); otherwise they are left empty.
/// Throws io_error naming the path and line on a missing file or malformed line, and on a `v` or `vn` component
/// that is NaN, infinite or beyond the range of paintsph::real (naming the component, the value and the range).
[[nodiscard]] render::triangle_mesh read_obj(const std::filesystem::path& path);

}  // namespace io

PAINTSPH_NAMESPACE_END
