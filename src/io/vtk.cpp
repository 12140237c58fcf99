#include "paintsph/io/vtk.hpp"

#include <string>
#include <vector>

#include "file_buffer.hpp"
#include "paintsph/core/error.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace io {

void write_particles_vtu(const std::filesystem::path& path, const particle_set& set, const particle_fields& fields,
                         std::span<const std::uint8_t> skip) {
  if (!skip.empty() && skip.size() != set.size())
    throw config_error("skip.size()", fmt::format("{}", skip.size()), fmt::format("0 or the particle count {}", set.size()));
  std::vector<std::size_t> keep;
  keep.reserve(set.size());
  for (std::size_t i = 0; i < set.size(); ++i)
    if (skip.empty() || skip[i] == 0) keep.push_back(i);
  const std::size_t n = keep.size(), K = set.pigment_count();
  const char* float_type = is_double_precision ? "Float64" : "Float32";

  // Appended blocks: each is a UInt64 byte count followed by the bytes; `offset` counts from the '_'.
  std::string blob, arrays, points, cells;
  auto block = [&](auto&& fill) {
    const std::size_t offset = blob.size();
    const std::size_t at = blob.size();
    detail::put(blob, std::uint64_t{0});
    fill();
    const std::uint64_t bytes = blob.size() - at - sizeof(std::uint64_t);
    std::string hdr;
    detail::put(hdr, bytes);
    blob.replace(at, sizeof(std::uint64_t), hdr);
    return offset;
  };
  auto array_tag = [](const char* type, const char* name, std::size_t comps, std::size_t offset) {
    return fmt::format("        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"appended\" offset=\"{}\"/>\n", type,
                       name, comps, offset);
  };
  points += array_tag(float_type, "position", 3, block([&] {
                        for (auto i : keep)
                          for (int a = 0; a < 3; ++a) detail::put(blob, set.positions()[i][a]);
                      }));
  if (fields.velocity)
    arrays += array_tag(float_type, "velocity", 3, block([&] {
                          for (auto i : keep)
                            for (int a = 0; a < 3; ++a) detail::put(blob, set.velocities()[i][a]);
                        }));
  if (fields.density)
    arrays += array_tag(float_type, "density", 1, block([&] {
                          for (auto i : keep) detail::put(blob, set.densities()[i]);
                        }));
  if (fields.pressure)
    arrays += array_tag(float_type, "pressure", 1, block([&] {
                          for (auto i : keep) detail::put(blob, set.pressures()[i]);
                        }));
  if (fields.concentrations && K > 0)
    arrays += array_tag(float_type, "concentration", K, block([&] {
                          for (auto i : keep)
                            for (real c : set.concentration(i)) detail::put(blob, c);
                        }));
  if (fields.material)
    arrays += array_tag("UInt16", "material", 1, block([&] {
                          for (auto i : keep) detail::put(blob, set.materials()[i]);
                        }));
  if (fields.id)
    arrays += array_tag("UInt32", "id", 1, block([&] {
                          for (auto i : keep) detail::put(blob, set.ids()[i]);
                        }));
  // One VTK_VERTEX (type 1) cell per particle.
  cells += array_tag("Int64", "connectivity", 1, block([&] {
                       for (std::size_t k = 0; k < n; ++k) detail::put(blob, static_cast<std::int64_t>(k));
                     }));
  cells += array_tag("Int64", "offsets", 1, block([&] {
                       for (std::size_t k = 0; k < n; ++k) detail::put(blob, static_cast<std::int64_t>(k + 1));
                     }));
  cells += array_tag("UInt8", "types", 1, block([&] {
                       for (std::size_t k = 0; k < n; ++k) detail::put(blob, std::uint8_t{1});
                     }));

  std::string out;
  out.reserve(blob.size() + 2048);
  out += "<?xml version=\"1.0\"?>\n";
  out += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  out += "  <UnstructuredGrid>\n";
  out += fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, n);
  out += "      <PointData>\n" + arrays + "      </PointData>\n";
  out += "      <Points>\n" + points + "      </Points>\n";
  out += "      <Cells>\n" + cells + "      </Cells>\n";
  out += "    </Piece>\n  </UnstructuredGrid>\n  <AppendedData encoding=\"raw\">\n   _";
  out += blob;
  out += "\n  </AppendedData>\n</VTKFile>\n";
  detail::write_file(path, out);
}

}  // namespace io

PAINTSPH_NAMESPACE_END
