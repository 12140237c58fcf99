// libFuzzer target: io::read_obj on arbitrary bytes. Must return a mesh with finite values, in-range face
// indices and normals either empty or one per vertex, or throw io_error.
#include "fuzz_util.hpp"
#include "paintsph/io/obj.hpp"

namespace ps = paintsph;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& path = fuzz::write_input("obj", data, size);
  (void)fuzz::clear_error([&] {
    const ps::render::triangle_mesh m = ps::io::read_obj(path);
    fuzz::require(m.normals.empty() || m.normals.size() == m.positions.size(), "normals of another size");
    for (const auto& x : m.positions) fuzz::require(fuzz::finite(x), "a non-finite position");
    for (const auto& v : m.normals) fuzz::require(fuzz::finite(v), "a non-finite normal");
    for (const auto& tri : m.triangles)
      for (const auto i : tri) fuzz::require(i < m.positions.size(), "a face index out of range");
  });
  return 0;
}
