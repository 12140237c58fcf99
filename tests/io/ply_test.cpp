#include <catch2/catch.hpp>

#include <fstream>

#include "io_test_util.hpp"
#include "paintsph/core/error.hpp"
#include "paintsph/io/ply.hpp"
#include "paintsph/render/surface.hpp"

namespace ps = paintsph;
using ps::real;

TEST_CASE("ply particles round-trip every attribute exactly", "[io][ply]") {
  io_test::temp_dir dir("ply_particles");
  const auto set = io_test::sample_particles(1000, 3);
  const auto path = dir.path / "sub" / "particles.ply";  // the missing folder is created
  ps::io::write_particles_ply(path, set, ps::io::particle_fields::all());
  const auto t = ps::io::read_particles_ply(path);
  REQUIRE(t.size() == set.size());
  REQUIRE(t.pigments == 3);
  CHECK(std::equal(t.positions.begin(), t.positions.end(), set.positions().begin()));
  CHECK(std::equal(t.velocities.begin(), t.velocities.end(), set.velocities().begin()));
  CHECK(std::equal(t.densities.begin(), t.densities.end(), set.densities().begin()));
  CHECK(std::equal(t.pressures.begin(), t.pressures.end(), set.pressures().begin()));
  CHECK(std::equal(t.concentrations.begin(), t.concentrations.end(), set.concentrations().begin()));
  CHECK(std::equal(t.materials.begin(), t.materials.end(), set.materials().begin()));
  CHECK(std::equal(t.ids.begin(), t.ids.end(), set.ids().begin()));
}

TEST_CASE("ply particles write only the chosen attributes and leave skipped particles out", "[io][ply]") {
  io_test::temp_dir dir("ply_subset");
  const auto set = io_test::sample_particles(100, 2);
  std::vector<std::uint8_t> skip(set.size(), 0);
  for (std::size_t i = 0; i < skip.size(); i += 4) skip[i] = 1;
  ps::io::particle_fields f;
  f.density = true;
  f.id = true;
  const auto path = dir.path / "subset.ply";
  ps::io::write_particles_ply(path, set, f, skip);
  const auto t = ps::io::read_particles_ply(path);
  REQUIRE(t.size() == 75);
  CHECK(t.velocities.empty());
  CHECK(t.pressures.empty());
  CHECK(t.concentrations.empty());
  CHECK(t.materials.empty());
  REQUIRE(t.ids.size() == 75);
  std::size_t k = 0;
  for (std::size_t i = 0; i < set.size(); ++i) {
    if (skip[i] != 0) continue;
    CHECK(t.ids[k] == set.ids()[i]);
    CHECK(t.positions[k] == set.positions()[i]);
    CHECK(t.densities[k] == set.densities()[i]);
    ++k;
  }
  // The file is exactly header + 75 records of 3 + 1 reals and a uint.
  const auto size = std::filesystem::file_size(path);
  CHECK(size > 75 * (4 * sizeof(real) + 4));
  CHECK(size < 75 * (4 * sizeof(real) + 4) + 400);
  const std::vector<std::uint8_t> wrong(3, 0);
  CHECK_THROWS_AS(ps::io::write_particles_ply(path, set, f, wrong), ps::config_error);
}

TEST_CASE("ply mesh round-trips an extracted surface exactly", "[io][ply]") {
  io_test::temp_dir dir("ply_mesh");
  std::vector<ps::vec3> pts;
  for (int k = -3; k <= 3; ++k)
    for (int j = -3; j <= 3; ++j)
      for (int i = -3; i <= 3; ++i)
        if (i * i + j * j + k * k <= 9) pts.emplace_back(real(0.01) * real(i), real(0.01) * real(j), real(0.01) * real(k));
  ps::render::surface_settings st;
  st.cell_size = real(0.005);
  st.kernel_radius = real(0.02);
  st.particle_radius = real(0.005);
  const auto mesh = ps::render::extract_surface({pts, {}, {}}, st);
  REQUIRE(!mesh.empty());
  const auto path = dir.path / "mesh.ply";
  ps::io::write_mesh_ply(path, mesh);
  const auto back = ps::io::read_mesh_ply(path);
  CHECK(back.positions == mesh.positions);
  CHECK(back.normals == mesh.normals);
  CHECK(back.triangles == mesh.triangles);
  CHECK(ps::render::check_edges(back).watertight());
}

TEST_CASE("ply reader accepts other property types and fan-triangulates polygons", "[io][ply]") {
  io_test::temp_dir dir("ply_foreign");
  // A square as one quad, written by hand with double coordinates, an extra element and int indices.
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
      "property uchar red\nelement face 1\nproperty list uchar int vertex_index\nelement extra 2\nproperty short q\nend_header\n";
  auto put = [&](auto v) { s.append(reinterpret_cast<const char*>(&v), sizeof(v)); };
  const double xy[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (const auto& c : xy) {
    put(c[0]);
    put(c[1]);
    put(0.0);
    put(std::uint8_t{200});
  }
  put(std::uint8_t{4});
  for (std::int32_t i : {0, 1, 2, 3}) put(i);
  put(std::int16_t{1});
  put(std::int16_t{2});
  const auto path = dir.path / "quad.ply";
  std::ofstream(path, std::ios::binary) << s;
  const auto m = ps::io::read_mesh_ply(path);
  REQUIRE(m.vertex_count() == 4);
  REQUIRE(m.triangle_count() == 2);
  CHECK(m.triangles[1] == std::array<std::uint32_t, 3>{0, 2, 3});
  CHECK(m.normals.empty());
  CHECK(m.positions[2] == ps::vec3(1, 1, 0));
}

TEST_CASE("ply io errors name the path", "[io][ply]") {
  io_test::temp_dir dir("ply_errors");
  const auto set = io_test::sample_particles(10, 1);
  // Unwritable: the parent "folder" is a regular file.
  const auto blocker = dir.path / "file";
  std::ofstream(blocker) << "x";
  CHECK_THROWS_WITH(ps::io::write_particles_ply(blocker / "p.ply", set), Catch::Contains((blocker / "p.ply").string()));
  CHECK_THROWS_AS(ps::io::write_mesh_ply(blocker / "m.ply", {}), ps::io_error);
  CHECK_THROWS_WITH(ps::io::read_particles_ply(dir.path / "missing.ply"), Catch::Contains("missing.ply"));
  std::ofstream(dir.path / "text.ply") << "hello";
  CHECK_THROWS_WITH(ps::io::read_particles_ply(dir.path / "text.ply"), Catch::Contains("not a PLY"));
  std::ofstream(dir.path / "ascii.ply") << "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n";
  CHECK_THROWS_WITH(ps::io::read_particles_ply(dir.path / "ascii.ply"), Catch::Contains("ascii"));
  // Truncated: drop the last bytes of a valid file.
  ps::io::write_particles_ply(dir.path / "full.ply", set, ps::io::particle_fields::all());
  const std::string bytes = io_test::read_bytes(dir.path / "full.ply");
  std::ofstream(dir.path / "cut.ply", std::ios::binary) << bytes.substr(0, bytes.size() - 5);
  CHECK_THROWS_WITH(ps::io::read_particles_ply(dir.path / "cut.ply"), Catch::Contains("truncated") && Catch::Contains("cut.ply"));
  // A mesh whose face points past the vertices.
  ps::render::triangle_mesh bad;
  bad.positions = {ps::vec3::Zero(), ps::vec3::UnitX(), ps::vec3::UnitY()};
  bad.triangles = {{0, 1, 7}};
  ps::io::write_mesh_ply(dir.path / "bad.ply", bad);
  CHECK_THROWS_WITH(ps::io::read_mesh_ply(dir.path / "bad.ply"), Catch::Contains("vertex 7"));
}
