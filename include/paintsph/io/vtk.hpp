#pragma once
/// @file
/// VTK XML UnstructuredGrid (.vtu) for particles, readable by ParaView: every particle is a VTK_VERTEX
/// cell; attributes are point data. Data is appended raw (binary, little-endian, UInt64 block headers).

#include <filesystem>
#include <span>

#include "paintsph/core/particle_set.hpp"
#include "paintsph/io/particle_table.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace io {

/// Writes the particles of `set`: Points (position) plus point data arrays "velocity" (3 components),
/// "density", "pressure", "concentration" (K components), "material" (UInt16) and "id" (UInt32) as
/// chosen. Particles whose `skip` flag is non-zero are left out (skip empty = none; otherwise its size must
/// equal set.size(), else config_error). Writes to a temporary sibling file renamed over `path` when complete (a failed write leaves a file
/// already there untouched) and creates missing parent folders; throws io_error naming the path.
void write_particles_vtu(const std::filesystem::path& path, const particle_set& set, const particle_fields& fields = {},
                         std::span<const std::uint8_t> skip = {});

}  // namespace io

PAINTSPH_NAMESPACE_END
