#include <catch2/catch.hpp>

#include <cstring>
#include <fstream>
#include <map>

#include "io_test_util.hpp"
#include "paintsph/core/error.hpp"
#include "paintsph/io/vtk.hpp"

namespace ps = paintsph;
using ps::real;

namespace {
struct vtu_array {
  std::string type;
  std::size_t components = 0;
  std::string bytes;  // decoded appended block
};

// A reader just good enough to check our own files: DataArray tags and the raw appended blocks.
std::map<std::string, vtu_array> read_vtu(const std::filesystem::path& path, std::size_t& points) {
  const std::string s = io_test::read_bytes(path);
  const std::size_t app = s.find("<AppendedData encoding=\"raw\">");
  REQUIRE(app != std::string::npos);
  const std::size_t base = s.find('_', app) + 1;
  const std::string head = s.substr(0, app);
  // Attribute value `key="..."` inside [from, to).
  auto attr = [&](std::size_t from, std::size_t to, const std::string& key) {
    const std::size_t k = s.find(key + "=\"", from);
    REQUIRE((k != std::string::npos && k < to));
    const std::size_t b = k + key.size() + 2, e = s.find('"', b);
    return s.substr(b, e - b);
  };
  const std::size_t piece = head.find("<Piece");
  REQUIRE(piece != std::string::npos);
  points = std::stoul(attr(piece, app, "NumberOfPoints"));
  CHECK(std::stoul(attr(piece, app, "NumberOfCells")) == points);
  CHECK(head.find("header_type=\"UInt64\"") != std::string::npos);
  CHECK(s.rfind("</VTKFile>") != std::string::npos);
  std::map<std::string, vtu_array> out;
  for (std::size_t t = head.find("<DataArray"); t != std::string::npos; t = head.find("<DataArray", t + 1)) {
    const std::size_t end = head.find("/>", t);
    vtu_array a;
    a.type = attr(t, end, "type");
    a.components = std::stoul(attr(t, end, "NumberOfComponents"));
    CHECK(attr(t, end, "format") == "appended");
    const std::size_t off = base + std::stoul(attr(t, end, "offset"));
    std::uint64_t n = 0;
    std::memcpy(&n, s.data() + off, 8);
    REQUIRE(off + 8 + n <= s.size());
    a.bytes = s.substr(off + 8, n);
    out[attr(t, end, "Name")] = a;
  }
  return out;
}

template <class T>
std::vector<T> as(const vtu_array& a) {
  std::vector<T> v(a.bytes.size() / sizeof(T));
  std::memcpy(v.data(), a.bytes.data(), v.size() * sizeof(T));
  return v;
}
}  // namespace

TEST_CASE("vtk vtu file holds the chosen particle attributes in its appended data", "[io][vtk]") {
  io_test::temp_dir dir("vtu");
  const auto set = io_test::sample_particles(200, 4);
  std::vector<std::uint8_t> skip(set.size(), 0);
  skip[0] = skip[199] = 1;
  ps::io::particle_fields f = ps::io::particle_fields::all();
  f.pressure = false;
  const auto path = dir.path / "out" / "particles.vtu";
  ps::io::write_particles_vtu(path, set, f, skip);
  std::size_t n = 0;
  const auto arrays = read_vtu(path, n);
  REQUIRE(n == 198);
  CHECK(arrays.count("pressure") == 0);
  for (const char* name : {"position", "velocity", "density", "concentration", "material", "id", "connectivity", "offsets", "types"})
    CHECK(arrays.count(name) == 1);
  const auto pos = as<real>(arrays.at("position"));
  const auto conc = as<real>(arrays.at("concentration"));
  const auto ids = as<std::uint32_t>(arrays.at("id"));
  const auto mats = as<std::uint16_t>(arrays.at("material"));
  const auto offs = as<std::int64_t>(arrays.at("offsets"));
  const auto types = as<std::uint8_t>(arrays.at("types"));
  REQUIRE(pos.size() == 3 * n);
  REQUIRE(conc.size() == 4 * n);
  CHECK(arrays.at("concentration").components == 4);
  CHECK(arrays.at("position").type == (ps::is_double_precision ? "Float64" : "Float32"));
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = k + 1;  // particle 0 was skipped
    CHECK(ids[k] == set.ids()[i]);
    CHECK(mats[k] == set.materials()[i]);
    CHECK(ps::vec3(pos[3 * k], pos[3 * k + 1], pos[3 * k + 2]) == set.positions()[i]);
    CHECK(conc[4 * k + 3] == set.concentration(i)[3]);
    CHECK(offs[k] == static_cast<std::int64_t>(k + 1));
    CHECK(types[k] == 1);
  }
}

TEST_CASE("vtk vtu errors name the path and the field", "[io][vtk]") {
  io_test::temp_dir dir("vtu_errors");
  const auto set = io_test::sample_particles(5, 1);
  const auto blocker = dir.path / "file";
  std::ofstream(blocker) << "x";
  CHECK_THROWS_WITH(ps::io::write_particles_vtu(blocker / "p.vtu", set), Catch::Contains((blocker / "p.vtu").string()));
  const std::vector<std::uint8_t> wrong(2, 0);
  CHECK_THROWS_WITH(ps::io::write_particles_vtu(dir.path / "p.vtu", set, {}, wrong), Catch::Contains("skip.size()"));
  // An empty set is still a valid file.
  ps::io::write_particles_vtu(dir.path / "empty.vtu", ps::particle_set(2), ps::io::particle_fields::all());
  std::size_t n = 7;
  (void)read_vtu(dir.path / "empty.vtu", n);
  CHECK(n == 0);
}
