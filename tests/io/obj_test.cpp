#include <catch2/catch.hpp>

#include <fstream>

#include "io_test_util.hpp"
#include "paintsph/core/error.hpp"
#include "paintsph/io/obj.hpp"
#include "paintsph/render/surface.hpp"

namespace ps = paintsph;
using ps::real;

TEST_CASE("obj mesh round-trips positions, normals and faces exactly", "[io][obj]") {
  io_test::temp_dir dir("obj_roundtrip");
  std::vector<ps::vec3> pts;
  for (int k = -2; k <= 2; ++k)
    for (int j = -2; j <= 2; ++j)
      for (int i = -3; i <= 3; ++i) pts.emplace_back(real(0.013) * real(i), real(0.011) * real(j), real(0.01) * real(k));
  ps::render::surface_settings st;
  st.cell_size = real(0.0047);
  st.kernel_radius = real(0.021);
  st.particle_radius = real(0.006);
  const auto mesh = ps::render::extract_surface({pts, {}, {}}, st);
  REQUIRE(!mesh.empty());
  const auto path = dir.path / "nested" / "mesh.obj";
  ps::io::write_obj(path, mesh);
  const auto back = ps::io::read_obj(path);
  CHECK(back.positions == mesh.positions);
  CHECK(back.normals == mesh.normals);
  CHECK(back.triangles == mesh.triangles);

  auto plain = mesh;
  plain.normals.clear();
  ps::io::write_obj(dir.path / "plain.obj", plain);
  const auto p2 = ps::io::read_obj(dir.path / "plain.obj");
  CHECK(p2.normals.empty());
  CHECK(p2.triangles == mesh.triangles);
}

TEST_CASE("obj reader handles slashes, negative indices, polygons and comments", "[io][obj]") {
  io_test::temp_dir dir("obj_forms");
  std::ofstream(dir.path / "forms.obj") << "# a comment\no thing\nv 0 0 0\nv 1 0 0\r\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n"
                                           "usemtl x\nf 1/1 2/1 3/1 4/1\nf -4//1 -2//1 -1//1\n";
  const auto m = ps::io::read_obj(dir.path / "forms.obj");
  REQUIRE(m.vertex_count() == 4);
  REQUIRE(m.triangle_count() == 3);
  CHECK(m.triangles[0] == std::array<std::uint32_t, 3>{0, 1, 2});
  CHECK(m.triangles[1] == std::array<std::uint32_t, 3>{0, 2, 3});
  CHECK(m.triangles[2] == std::array<std::uint32_t, 3>{0, 2, 3});
  CHECK(m.normals.empty());  // the first face gives no normals, so they are not per-vertex
}

TEST_CASE("obj io errors name the path and line", "[io][obj]") {
  io_test::temp_dir dir("obj_errors");
  const auto blocker = dir.path / "file";
  std::ofstream(blocker) << "x";
  CHECK_THROWS_WITH(ps::io::write_obj(blocker / "m.obj", {}), Catch::Contains((blocker / "m.obj").string()));
  CHECK_THROWS_WITH(ps::io::read_obj(dir.path / "missing.obj"), Catch::Contains("missing.obj"));
  std::ofstream(dir.path / "bad.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n";
  CHECK_THROWS_WITH(ps::io::read_obj(dir.path / "bad.obj"), Catch::Contains("line 4") && Catch::Contains("out of range"));
  std::ofstream(dir.path / "bad2.obj") << "v 0 zero 0\n";
  CHECK_THROWS_WITH(ps::io::read_obj(dir.path / "bad2.obj"), Catch::Contains("line 1"));
}
