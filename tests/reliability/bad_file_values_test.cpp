// Bad-input corpus, part 4: values stored in a file. The readers must refuse a NaN, an infinity or a number
// beyond the range of paintsph::real (a double of 1e300 read into a float build) with an io_error naming the path,
// the field, the value and the valid range; and headers whose claims cannot be bounded by the file size must
// neither allocate for them nor walk them (found by the fuzz targets of tests/fuzz, whose corpus keeps these).
#include <catch2/catch.hpp>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <limits>

#include "bad_input.hpp"
#include "paintsph/io/obj.hpp"
#include "paintsph/io/ply.hpp"
#include "paintsph/io/png.hpp"

namespace ps = paintsph;
namespace fs = std::filesystem;
using bad_input::bad_case;
using bad_input::be32;
using bad_input::bytes;
using bad_input::ply;
using bad_input::put_bytes;

namespace {

constexpr float fnan = std::numeric_limits<float>::quiet_NaN();
constexpr float finf = std::numeric_limits<float>::infinity();

const std::string xyz = "property float x\nproperty float y\nproperty float z\n";

}  // namespace

TEST_CASE("bad input: readers refuse NaN, infinite and out-of-range values stored in the file") {
  const fs::path d = bad_input::scratch_dir("file_values");
  auto file = [&](const std::string& name, const std::string& data) {
    put_bytes(d / name, data);
    return d / name;
  };
  const std::string all = "element vertex 2\n" + xyz +
                          "property float vx\nproperty float vy\nproperty float vz\nproperty float density\nproperty float pressure\n"
                          "property float c0\n";
  const std::string good_row = bytes<float>({0, 0, 0, 0, 0, 0, 1000, 0, 0.5f});
  auto with = [&](std::size_t k, float v) {  // the second row with its k-th value replaced
    std::string row = good_row;
    std::memcpy(row.data() + 4 * k, &v, 4);
    return ply(all, good_row + row);
  };
  const fs::path nan_x = file("nan_x.ply", with(0, fnan));
  const fs::path inf_y = file("inf_y.ply", with(1, finf));
  const fs::path nan_vz = file("nan_vz.ply", with(5, fnan));
  const fs::path inf_density = file("inf_density.ply", with(6, -finf));
  const fs::path nan_pressure = file("nan_pressure.ply", with(7, fnan));
  const fs::path nan_c0 = file("nan_c0.ply", with(8, fnan));
  const std::string mesh_header = "element vertex 3\n" + xyz + "property float nx\nproperty float ny\nproperty float nz\n";
  const std::string mesh_rows = bytes<float>({0, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 1});
  const fs::path mesh_nan = file("mesh_nan.ply", ply(mesh_header, mesh_rows + bytes<float>({0, fnan, 0, 0, 0, 1})));
  const fs::path mesh_inf_normal = file("mesh_inf_normal.ply", ply(mesh_header, mesh_rows + bytes<float>({0, 1, 0, 0, 0, finf})));
  const fs::path obj_nan = file("nan.obj", "v 0 0 0\nv nan 0 0\n");
  const fs::path obj_inf = file("inf.obj", "v 0 0 0\nv 0 0 1\nvn 0 -inf 0\n");
  const fs::path obj_1e400 = file("1e400.obj", "v 0 1e400 0\n");
  std::vector<bad_case> cases = {
      {"ply x NaN", [&] { (void)ps::io::read_particles_ply(nan_x); }, nan_x.string(), "vertex 1 has x = nan", "a finite number"},
      {"ply y inf", [&] { (void)ps::io::read_particles_ply(inf_y); }, inf_y.string(), "vertex 1 has y = inf", "a finite number"},
      {"ply vz NaN", [&] { (void)ps::io::read_particles_ply(nan_vz); }, nan_vz.string(), "vertex 1 has vz = nan", "a finite number"},
      {"ply density -inf", [&] { (void)ps::io::read_particles_ply(inf_density); }, inf_density.string(), "vertex 1 has density = -inf",
       "a finite number"},
      {"ply pressure NaN", [&] { (void)ps::io::read_particles_ply(nan_pressure); }, nan_pressure.string(), "vertex 1 has pressure = nan",
       "a finite number"},
      {"ply concentration NaN", [&] { (void)ps::io::read_particles_ply(nan_c0); }, nan_c0.string(), "vertex 1 has c0 = nan",
       "a finite number"},
      {"mesh ply position NaN", [&] { (void)ps::io::read_mesh_ply(mesh_nan); }, mesh_nan.string(), "vertex 2 has y = nan",
       "a finite number"},
      {"mesh ply normal inf", [&] { (void)ps::io::read_mesh_ply(mesh_inf_normal); }, mesh_inf_normal.string(), "vertex 2 has nz = inf",
       "a finite number"},
      {"obj vertex NaN", [&] { (void)ps::io::read_obj(obj_nan); }, obj_nan.string(), "line 2: 'v' has x = nan", "a finite number"},
      {"obj normal -inf", [&] { (void)ps::io::read_obj(obj_inf); }, obj_inf.string(), "line 3: 'vn' has y = -inf", "a finite number"},
      {"obj vertex 1e400", [&] { (void)ps::io::read_obj(obj_1e400); }, obj_1e400.string(), "line 1: 'v' has y = inf", "a finite number"},
  };
  // Values a double holds but a float does not become inf in a float build: refused there too.
  const fs::path ply_1e300 =
      file("1e300.ply", ply("element vertex 1\nproperty double x\nproperty double y\nproperty double z\n", bytes<double>({0, 1e300, 0})));
  const fs::path obj_1e39 = file("1e39.obj", "v 0 0 1e39\n");
  if constexpr (!ps::is_double_precision) {
    cases.push_back({"ply double 1e300 in a float build", [&] { (void)ps::io::read_particles_ply(ply_1e300); }, ply_1e300.string(),
                     "vertex 0 has y = 1e+300", "magnitude at most 3.402823e+38"});
    cases.push_back({"obj 1e39 in a float build", [&] { (void)ps::io::read_obj(obj_1e39); }, obj_1e39.string(), "'v' has z = 1e+39",
                     "magnitude at most 3.402823e+38"});
  } else {
    CHECK(ps::io::read_particles_ply(ply_1e300).positions[0].y() == ps::real(1e300));
  }
  CHECK(bad_input::run<ps::io_error>(cases) >= 11);
}

TEST_CASE("bad input: header claims that the file size cannot bound are neither allocated nor walked") {
  const fs::path d = bad_input::scratch_dir("file_claims");
  // An element without properties takes no bytes, so a claim of 1e18 rows passed the size check and the reader
  // then walked the rows one by one (a hang, found by fuzz_ply).
  const fs::path empty_rows = d / "empty_rows.ply";
  put_bytes(empty_rows, ply("element edge 1000000000000000000\nelement vertex 1\n" + xyz, bytes<float>({1, 2, 3})));
  const auto start = std::chrono::steady_clock::now();
  const ps::io::particle_table t = ps::io::read_particles_ply(empty_rows);
  const ps::render::triangle_mesh m = ps::io::read_mesh_ply(empty_rows);
  CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(5));
  REQUIRE(t.size() == 1);
  CHECK(t.positions[0] == ps::vec3(1, 2, 3));
  CHECK(m.positions.size() == 1);

  // Two vertex elements in a mesh: the second resized the positions and kept the first's normals (found by fuzz_ply).
  const fs::path two = d / "two_vertex_elements.ply";
  put_bytes(two, ply("element vertex 1\n" + xyz + "property float nx\nproperty float ny\nproperty float nz\nelement vertex 0\n" + xyz,
                     bytes<float>({0, 0, 0, 0, 0, 1})));
  CHECK(bad_input::run<ps::io_error>({{"mesh ply with two vertex elements", [&] { (void)ps::io::read_mesh_ply(two); }, two.string(),
                                       "more than one vertex element"}}) == 1);

  // 16000 x 16000 RGBA pixels (1 GiB, under io::max_png_pixels) claimed by a 61-byte file: deflate expands at most
  // 1032:1, so read_png refuses it before allocating the pixels.
  auto chunk = [](const std::string& type, const std::string& data) {
    std::uint32_t c = 0xffffffffu;
    for (const char ch : type + data) {
      c ^= static_cast<std::uint8_t>(ch);
      for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
    }
    return be32(static_cast<std::uint32_t>(data.size())) + type + data + be32(c ^ 0xffffffffu);
  };
  const fs::path claims = d / "claims.png";
  put_bytes(claims, std::string("\x89PNG\r\n\x1a\n", 8) +
                        chunk("IHDR", be32(16000) + be32(16000) + std::string("\x08\x06\x00\x00\x00", 5)) +
                        chunk("IDAT", std::string("\x78\x9c\x03\x00", 4)) + chunk("IEND", ""));
  CHECK(bad_input::run<ps::io_error>({{"png claiming 1 GiB of pixels in 61 bytes", [&] { (void)ps::io::read_png(claims); }, claims.string(),
                                       "claims 16000 x 16000 pixels", "more than its 61 bytes can hold compressed"}}) == 1);
}
