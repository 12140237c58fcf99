#pragma once
/// @file
/// Binary little-endian PLY for particles and triangle meshes, and readers for both.
///
/// Particles: one `vertex` element with float (double in double-precision builds) properties
/// x y z [vx vy vz] [density] [pressure] [c0 .. c(K-1)], then [material] as ushort and [id] as uint.
/// Meshes: `vertex` with x y z [nx ny nz] and `face` with `property list uchar uint vertex_indices`.
/// The readers accept any binary_little_endian PLY with those property names (any numeric type; faces
/// with more than three vertices are fan-triangulated); ASCII and big-endian files are rejected.

#include <filesystem>
#include <span>

#include "paintsph/core/particle_set.hpp"
#include "paintsph/io/particle_table.hpp"
#include "paintsph/render/mesh.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace io {

/// Writes the particles of `set` (position plus the chosen attributes). Particles whose `skip` flag is
/// non-zero are left out (`skip` empty = none; otherwise its size must equal set.size(), else config_error).
/// Writes to a temporary sibling file renamed over `path` when complete (a failed write leaves a file already there untouched) and creates
/// missing parent folders; throws io_error naming the path when it cannot write.
void write_particles_ply(const std::filesystem::path& path, const particle_set& set, const particle_fields& fields = {},
                         std::span<const std::uint8_t> skip = {});

/// Reads a particle PLY (as written above, or any binary PLY with x y z). Throws io_error naming the path
/// when the file is missing, not a binary little-endian PLY, truncated, or has no x y z, and when a real attribute
/// (x y z, velocity, density, pressure, c<k>) is NaN, infinite or beyond the range of paintsph::real (naming the
/// vertex, the property, the value and the range). The element counts of the
/// header are checked against the file size before anything is allocated (a header claiming 4e9 vertices in a
/// small file is an io_error, not std::bad_alloc).
[[nodiscard]] particle_table read_particles_ply(const std::filesystem::path& path);

/// Writes a triangle mesh (normals too when mesh.normals is filled), staged like write_particles_ply (a failed
/// write leaves a file already there untouched). Throws io_error naming the path.
void write_mesh_ply(const std::filesystem::path& path, const render::triangle_mesh& mesh);

/// Reads a triangle mesh. Throws io_error naming the path on a missing, malformed or truncated file, more than one
/// vertex element, an
/// out-of-range vertex index, or a position or normal component that is NaN, infinite or beyond the range of
/// paintsph::real.
[[nodiscard]] render::triangle_mesh read_mesh_ply(const std::filesystem::path& path);

}  // namespace io

PAINTSPH_NAMESPACE_END
