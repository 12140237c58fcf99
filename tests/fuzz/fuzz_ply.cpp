// libFuzzer target: io::read_particles_ply and io::read_mesh_ply on the same bytes. Each must return a table or
// mesh whose arrays agree in size, with finite values and in-range face indices, or throw io_error.
#include "fuzz_util.hpp"
#include "paintsph/io/ply.hpp"

namespace ps = paintsph;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& path = fuzz::write_input("ply", data, size);
  (void)fuzz::clear_error([&] {
    const ps::io::particle_table t = ps::io::read_particles_ply(path);
    const std::size_t n = t.size();
    fuzz::require(t.velocities.empty() || t.velocities.size() == n, "velocities of another size");
    fuzz::require(t.densities.empty() || t.densities.size() == n, "densities of another size");
    fuzz::require(t.pressures.empty() || t.pressures.size() == n, "pressures of another size");
    fuzz::require(t.materials.empty() || t.materials.size() == n, "materials of another size");
    fuzz::require(t.ids.empty() || t.ids.size() == n, "ids of another size");
    fuzz::require(t.concentrations.size() == n * t.pigments, "concentrations of another size");
    for (const auto& x : t.positions) fuzz::require(fuzz::finite(x), "a non-finite position");
    for (const auto& v : t.velocities) fuzz::require(fuzz::finite(v), "a non-finite velocity");
    for (const auto r : t.densities) fuzz::require(std::isfinite(r), "a non-finite density");
    for (const auto p : t.pressures) fuzz::require(std::isfinite(p), "a non-finite pressure");
    for (const auto c : t.concentrations) fuzz::require(std::isfinite(c), "a non-finite concentration");
  });
  (void)fuzz::clear_error([&] {
    const ps::render::triangle_mesh m = ps::io::read_mesh_ply(path);
    fuzz::require(m.normals.empty() || m.normals.size() == m.positions.size(), "normals of another size");
    for (const auto& x : m.positions) fuzz::require(fuzz::finite(x), "a non-finite mesh position");
    for (const auto& v : m.normals) fuzz::require(fuzz::finite(v), "a non-finite mesh normal");
    for (const auto& tri : m.triangles)
      for (const auto i : tri) fuzz::require(i < m.positions.size(), "a face index out of range");
  });
  return 0;
}
