// Bad-input corpus, part 3: every reader and writer (png, ply, obj, vtk), image masks, the splatter, the
// surface and Kubelka-Munk renderers and the ink canvas. Readers must throw an io_error naming the path and
// the trouble (and size arrays only after checking a header's claims against a limit or the file size);
// writers given bad input must throw before touching the output, so a file already there is not clobbered.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "bad_input.hpp"
#include "paintsph/core/image_mask.hpp"
#include "paintsph/core/particle_set.hpp"
#include "paintsph/ink/canvas.hpp"
#include "paintsph/io/obj.hpp"
#include "paintsph/io/ply.hpp"
#include "paintsph/io/png.hpp"
#include "paintsph/io/vtk.hpp"
#include "paintsph/render/kubelka_munk.hpp"
#include "paintsph/render/surface.hpp"
#include "paintsph/splat/splatter.hpp"

namespace ps = paintsph;
namespace fs = std::filesystem;
using bad_input::bad_case;
using bad_input::be32;
using bad_input::bytes;
using bad_input::pinf;
using bad_input::ply;
using bad_input::put_bytes;
using bad_input::qnan;
using ps::real;
using ps::vec3;

namespace {

// ---- a PNG written by hand, to claim any size in its header ----
std::uint32_t crc32(const std::string& data) {
  std::uint32_t c = 0xffffffffu;
  for (const char ch : data) {
    c ^= static_cast<std::uint8_t>(ch);
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return c ^ 0xffffffffu;
}
std::string chunk(const std::string& type, const std::string& data, bool good_crc = true) {
  return be32(static_cast<std::uint32_t>(data.size())) + type + data + be32(crc32(type + data) ^ (good_crc ? 0u : 1u));
}
// Signature, IHDR (8-bit RGBA) for w x h, an IDAT of a few junk bytes and IEND.
std::string png_claiming(std::uint32_t w, std::uint32_t h, bool good_crc = true) {
  const std::string sig("\x89PNG\r\n\x1a\n", 8);
  const std::string ihdr = be32(w) + be32(h) + std::string("\x08\x06\x00\x00\x00", 5);
  return sig + chunk("IHDR", ihdr, good_crc) + chunk("IDAT", std::string("\x78\x9c\x03\x00", 4)) + chunk("IEND", "");
}

// ---- PLY headers ----

ps::particle_set three_particles() {
  ps::particle_set p(1);
  for (int i = 0; i < 3; ++i) p.add(vec3(real(i), 0, 0), real(1e-3), 0);
  return p;
}

ps::render::triangle_mesh one_triangle() {
  ps::render::triangle_mesh m;
  m.positions = {vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0)};
  m.triangles = {{0, 1, 2}};
  return m;
}

}  // namespace

TEST_CASE("bad input: readers name the path and the trouble") {
  const fs::path d = bad_input::scratch_dir("readers");
  auto file = [&](const std::string& name, const std::string& data) {
    put_bytes(d / name, data);
    return d / name;
  };
  const fs::path missing = d / "missing.file";
  const fs::path text = file("text.png", "hello, this is not an image\n");
  const fs::path cut_png = file("cut.png", png_claiming(4, 4).substr(0, 20));
  const fs::path huge_png = file("huge.png", png_claiming(60000, 60000));
  const fs::path bad_crc_png = file("crc.png", png_claiming(4, 4, false));
  const fs::path zero_png = file("zero.png", png_claiming(0, 4));
  const std::string xyz = "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n";
  const fs::path ply_magic = file("magic.ply", "plx\nformat binary_little_endian 1.0\nend_header\n");
  const fs::path ply_ascii = file("ascii.ply", "ply\nformat ascii 1.0\n" + xyz + "end_header\n0 0 0\n");
  const fs::path ply_no_end = file("noend.ply", "ply\nformat binary_little_endian 1.0\n" + xyz);
  const fs::path ply_no_format = file("noformat.ply", "ply\n" + xyz + "end_header\n" + bytes<float>({0, 0, 0}));
  const fs::path ply_bad_count = file("count.ply", ply("element vertex -3\nproperty float x\n"));
  const fs::path ply_orphan = file("orphan.ply", ply("property float x\n"));
  const fs::path ply_type = file("type.ply", ply("element vertex 1\nproperty quaternion x\n"));
  const fs::path ply_no_vertex = file("novertex.ply", ply("element edge 1\nproperty float a\n", bytes<float>({1})));
  const fs::path ply_no_xyz = file("noxyz.ply", ply("element vertex 1\nproperty float x\nproperty float y\n", bytes<float>({0, 0})));
  const fs::path ply_short =
      file("short.ply", ply("element vertex 2\nproperty float x\nproperty float y\nproperty float z\n", bytes<float>({0, 0, 0, 1})));
  const fs::path ply_4e9 =
      file("4e9.ply", ply("element vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\n", bytes<float>({0, 0, 0})));
  const std::string tri_vertices = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string tri_body = bytes<float>({0, 0, 0, 1, 0, 0, 0, 1, 0});
  auto face = [](std::uint8_t n, std::initializer_list<std::uint32_t> idx) {
    std::string out(1, static_cast<char>(n));
    for (const std::uint32_t i : idx) out.append(reinterpret_cast<const char*>(&i), 4);
    return out;
  };
  const std::string face_header = "element face 1\nproperty list uchar uint vertex_indices\n";
  const fs::path mesh_range = file("range.ply", ply(tri_vertices + face_header, tri_body + face(3, {0, 1, 7})));
  const fs::path mesh_two = file("two.ply", ply(tri_vertices + face_header, tri_body + face(2, {0, 1})));
  const fs::path mesh_no_list =
      file("nolist.ply", ply(tri_vertices + "element face 1\nproperty uint a\n", tri_body + face(3, {}).substr(1) + "abcd"));
  const fs::path mesh_negative = file(
      "negative.ply", ply(tri_vertices + "element face 1\nproperty list char uint vertex_indices\n", tri_body + std::string(1, '\xff')));
  const fs::path mesh_4e9_faces = file(
      "faces.ply", ply(tri_vertices + "element face 4000000000\nproperty list uchar uint vertex_indices\n", tri_body + face(3, {0, 1, 2})));
  const std::string xyz_plus = "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n";
  const fs::path ply_material = file("material.ply", ply(xyz_plus + "property float material\n", bytes<float>({0, 0, 0, 1e30f})));
  const fs::path ply_id =
      file("id.ply", ply(xyz_plus + "property float id\n", bytes<float>({0, 0, 0, std::numeric_limits<float>::quiet_NaN()})));
  const fs::path mesh_float_count =
      file("fcount.ply", ply(tri_vertices + "element face 1\nproperty list float uint vertex_indices\n", tri_body + bytes<float>({1e30f})));
  const fs::path mesh_float_index = file("findex.ply", ply(tri_vertices + "element face 1\nproperty list uchar float vertex_indices\n",
                                                           tri_body + std::string(1, '\x03') + bytes<float>({0, 1, 1e20f})));
  const fs::path mesh_nan_index =
      file("nanindex.ply", ply(tri_vertices + "element face 1\nproperty list uchar float vertex_indices\n",
                               tri_body + std::string(1, '\x03') + bytes<float>({0, 1, std::numeric_limits<float>::quiet_NaN()})));
  const fs::path obj_short = file("short.obj", "v 0 0 0\nv 1 0\n");
  const fs::path obj_index = file("index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n");
  const fs::path obj_range = file("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  const fs::path obj_two = file("two.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n");
  const fs::path obj_corner = file("corner.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 /3/\n");
  const fs::path obj_zero = file("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");

  const std::vector<bad_case> cases = {
      {"png missing", [&] { (void)ps::io::read_png(missing); }, missing.string(), "cannot open"},
      {"png of text", [&] { (void)ps::io::read_png(text); }, text.string(), "not a PNG"},
      {"png cut short", [&] { (void)ps::io::read_png(cut_png); }, cut_png.string(), "cannot read"},
      {"png claiming 60000 x 60000 pixels", [&] { (void)ps::io::read_png(huge_png); }, huge_png.string(), "60000 x 60000 pixels",
       "io::max_png_pixels = 268435456"},
      {"png with a bad CRC", [&] { (void)ps::io::read_png(bad_crc_png); }, bad_crc_png.string(), "CRC"},
      {"png of zero width", [&] { (void)ps::io::read_png(zero_png); }, zero_png.string(), "cannot read"},
      {"ply missing", [&] { (void)ps::io::read_particles_ply(missing); }, missing.string(), "cannot open"},
      {"ply without magic", [&] { (void)ps::io::read_particles_ply(ply_magic); }, ply_magic.string(), "no 'ply' magic"},
      {"ply in ascii", [&] { (void)ps::io::read_particles_ply(ply_ascii); }, ply_ascii.string(), "format 'ascii' is not supported"},
      {"ply without end_header", [&] { (void)ps::io::read_particles_ply(ply_no_end); }, ply_no_end.string(), "no end_header"},
      {"ply without format", [&] { (void)ps::io::read_particles_ply(ply_no_format); }, ply_no_format.string(), "no format line"},
      {"ply negative count", [&] { (void)ps::io::read_particles_ply(ply_bad_count); }, ply_bad_count.string(), "bad element line"},
      {"ply property before element", [&] { (void)ps::io::read_particles_ply(ply_orphan); }, ply_orphan.string(),
       "property before any element"},
      {"ply unknown type", [&] { (void)ps::io::read_particles_ply(ply_type); }, ply_type.string(), "unknown property type 'quaternion'"},
      {"ply without vertices", [&] { (void)ps::io::read_particles_ply(ply_no_vertex); }, ply_no_vertex.string(), "no vertex element"},
      {"ply vertices without z", [&] { (void)ps::io::read_particles_ply(ply_no_xyz); }, ply_no_xyz.string(), "no x, y, z"},
      {"ply truncated", [&] { (void)ps::io::read_particles_ply(ply_short); }, ply_short.string(), "more than the 16 bytes"},
      {"ply claiming 4e9 vertices", [&] { (void)ps::io::read_particles_ply(ply_4e9); }, ply_4e9.string(), "claims 4000000000 'vertex' rows",
       "12 bytes each"},
      {"mesh ply claiming 4e9 vertices", [&] { (void)ps::io::read_mesh_ply(ply_4e9); }, ply_4e9.string(),
       "claims 4000000000 'vertex' rows"},
      {"mesh ply claiming 4e9 faces", [&] { (void)ps::io::read_mesh_ply(mesh_4e9_faces); }, mesh_4e9_faces.string(),
       "claims 4000000000 'face' rows"},
      {"mesh ply index out of range", [&] { (void)ps::io::read_mesh_ply(mesh_range); }, mesh_range.string(), "uses vertex 7 of 3"},
      {"mesh ply face of two vertices", [&] { (void)ps::io::read_mesh_ply(mesh_two); }, mesh_two.string(), "face 0 has 2 vertices"},
      {"mesh ply face without a list", [&] { (void)ps::io::read_mesh_ply(mesh_no_list); }, mesh_no_list.string(), "no vertex_indices"},
      {"mesh ply negative list length", [&] { (void)ps::io::read_mesh_ply(mesh_negative); }, mesh_negative.string(),
       "negative or non-finite list length"},
      {"ply material of 1e30", [&] { (void)ps::io::read_particles_ply(ply_material); }, ply_material.string(),
       "vertex 0 has material 1.00000001504", "a whole number in [0, 65535]"},
      {"ply id NaN", [&] { (void)ps::io::read_particles_ply(ply_id); }, ply_id.string(), "vertex 0 has id nan"},
      {"mesh ply list length 1e30", [&] { (void)ps::io::read_mesh_ply(mesh_float_count); }, mesh_float_count.string(),
       "list length 1.00000001504"},
      {"mesh ply vertex index 1e20", [&] { (void)ps::io::read_mesh_ply(mesh_float_index); }, mesh_float_index.string(),
       "vertex index 1.00000002004"},
      {"mesh ply vertex index NaN", [&] { (void)ps::io::read_mesh_ply(mesh_nan_index); }, mesh_nan_index.string(), "vertex index nan"},
      {"obj missing", [&] { (void)ps::io::read_obj(missing); }, missing.string(), "cannot open"},
      {"obj vertex of two numbers", [&] { (void)ps::io::read_obj(obj_short); }, obj_short.string(), "needs three numbers"},
      {"obj bad face index", [&] { (void)ps::io::read_obj(obj_index); }, obj_index.string(), "bad face index 'x'"},
      {"obj index out of range", [&] { (void)ps::io::read_obj(obj_range); }, obj_range.string(), "vertex index 9 out of range"},
      {"obj face of two vertices", [&] { (void)ps::io::read_obj(obj_two); }, obj_two.string(), "at least three vertices"},
      {"obj corner without a vertex", [&] { (void)ps::io::read_obj(obj_corner); }, obj_corner.string(), "no vertex index"},
      {"obj index zero", [&] { (void)ps::io::read_obj(obj_zero); }, obj_zero.string(), "vertex index 0 out of range"},
      {"image mask from a missing png", [&] { (void)ps::shapes::image_mask(missing, {}); }, missing.string(), "cannot open"},
      {"image mask from a huge png", [&] { (void)ps::shapes::image_mask(huge_png, {}); }, huge_png.string(), "max_png_pixels"},
  };
  CHECK(bad_input::run<ps::io_error>(cases) >= 30);
  CHECK(bad_input::read_bytes(huge_png) == png_claiming(60000, 60000));  // readers leave their input alone
}

TEST_CASE("bad input: writers reject bad input without clobbering the file") {
  const fs::path d = bad_input::scratch_dir("writers");
  const ps::particle_set p = three_particles();
  const ps::render::triangle_mesh mesh = one_triangle();
  ps::render::triangle_mesh bad_normals = mesh;
  bad_normals.normals = {vec3(0, 0, 1)};
  const std::vector<std::uint8_t> bad_skip(2, 0);
  // Every output already holds a good file.
  const fs::path png = d / "a.png", pply = d / "p.ply", mply = d / "m.ply", obj = d / "m.obj", vtu = d / "p.vtu";
  ps::io::write_png(png, ps::image(2, 2, {1, 2, 3, 255}));
  ps::io::write_particles_ply(pply, p);
  ps::io::write_mesh_ply(mply, mesh);
  ps::io::write_obj(obj, mesh);
  ps::io::write_particles_vtu(vtu, p);
  const std::array<fs::path, 5> outputs{png, pply, mply, obj, vtu};
  std::vector<std::string> before;
  for (const auto& f : outputs) before.push_back(bad_input::read_bytes(f));
  const fs::path a_file = pply / "under_a_file.ply";  // a path whose parent is a regular file

  const std::vector<bad_case> config_cases = {
      {"particle ply with a wrong skip size", [&] { ps::io::write_particles_ply(pply, p, {}, bad_skip); }, "skip.size()", "= 2 ",
       "the particle count 3"},
      {"vtu with a wrong skip size", [&] { ps::io::write_particles_vtu(vtu, p, {}, bad_skip); }, "skip.size()", "= 2 "},
      {"mesh ply with too few normals", [&] { ps::io::write_mesh_ply(mply, bad_normals); }, "triangle_mesh.normals.size()", "= 1 ",
       "positions.size() = 3"},
      {"obj with too few normals", [&] { ps::io::write_obj(obj, bad_normals); }, "triangle_mesh.normals.size()", "= 1 "},
  };
  const std::vector<bad_case> io_cases = {
      {"empty png", [&] { ps::io::write_png(png, ps::image()); }, png.string(), "the image is empty"},
      {"png onto a folder", [&] { ps::io::write_png(d, ps::image(2, 2)); }, d.string(), "cannot open"},
      {"particle ply under a file", [&] { ps::io::write_particles_ply(a_file, p); }, a_file.string(), "cannot open"},
      {"mesh ply onto a folder", [&] { ps::io::write_mesh_ply(d, mesh); }, d.string(), "cannot open"},
      {"obj under a file", [&] { ps::io::write_obj(a_file, mesh); }, a_file.string(), "cannot open"},
      {"vtu onto a folder", [&] { ps::io::write_particles_vtu(d, p); }, d.string(), "cannot open"},
      {"particle ply onto a full disk", [&] { ps::io::write_particles_ply("/dev/full", p); }, "/dev/full", "No space left on device"},
      {"png onto a full disk", [&] { ps::io::write_png("/dev/full", ps::image(64, 64)); }, "/dev/full", "No space left on device"},
  };
  const std::size_t n = bad_input::run<ps::config_error>(config_cases) + bad_input::run<ps::io_error>(io_cases);
  CHECK(n == 12);
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    INFO(outputs[k].string());
    CHECK(bad_input::read_bytes(outputs[k]) == before[k]);
  }
  CHECK(fs::is_directory(d));
  for (const auto& f : fs::directory_iterator(d)) CHECK(f.path().extension() != ".partial");  // no temporary file is left behind
  CHECK(fs::is_regular_file(pply));
  // Outputs are staged in a temporary file and renamed, except through a symlink, which stays a symlink.
  fs::create_symlink(pply, d / "link.ply");
  ps::io::write_particles_ply(d / "link.ply", p, ps::io::particle_fields::all());
  CHECK(fs::is_symlink(d / "link.ply"));
  CHECK(bad_input::read_bytes(pply) != before[1]);
}

TEST_CASE("bad input: image masks") {
  ps::image ink(8, 8, {0, 0, 0, 255});
  const ps::image blank(8, 8, {255, 255, 255, 255});
  auto mask = [&ink](auto edit) {
    return [&ink, edit] {
      ps::shapes::image_mask_settings st;
      edit(st);
      (void)ps::shapes::image_mask(ink, st);
    };
  };
  const ps::image big(1000, 1000, {0, 0, 0, 255});
  const std::vector<bad_case> cases = {
      {"threshold 1", mask([](auto& st) { st.threshold = 1; }), "image_mask.threshold", "= 1 "},
      {"threshold NaN", mask([](auto& st) { st.threshold = qnan; }), "image_mask.threshold", "nan"},
      {"no layers", mask([](auto& st) { st.layers = 0; }), "image_mask.layers", "= 0 ", "[1, 1024]"},
      {"2000 layers", mask([](auto& st) { st.layers = 2000; }), "image_mask.layers", "2000"},
      {"pixel size zero", mask([](auto& st) { st.pixel_size = 0; }), "image_mask.pixel_size", "= 0 "},
      {"layer spacing negative", mask([](auto& st) { st.layer_spacing = -1; }), "image_mask.layer_spacing", "-1"},
      {"origin NaN", mask([](auto& st) { st.origin = vec3(0, qnan, 0); }), "image_mask.origin", "nan"},
      {"zero u axis", mask([](auto& st) { st.u_axis = vec3::Zero(); }), "image_mask.u_axis", "a zero vector"},
      {"infinite normal", mask([](auto& st) { st.normal = vec3(0, pinf, 0); }), "image_mask.normal", "inf"},
      {"blank image", [&] { (void)ps::shapes::image_mask(blank, {}); }, "image_mask.threshold", "no pixel of the 8x8 image"},
      {"1e9 points",
       [&] {
         ps::shapes::image_mask_settings st;
         st.layers = 1000;
         (void)ps::shapes::image_mask(big, st);
       },
       "image_mask.layers", "1000000 ink pixels", "shapes::max_points = 100000000"},
  };
  CHECK(bad_input::run<ps::config_error>(cases) == 11);
}

TEST_CASE("bad input: splatter settings and sources") {
  const ps::particle_set set = [] {
    ps::particle_set p = three_particles();
    for (real& rho : p.densities()) rho = 1000;
    return p;
  }();
  const std::vector<real> field(3, real(1));
  const ps::splat::particle_source src = ps::splat::particle_source::of(set);
  ps::splat::grid_spec g;
  g.spacing = real(0.5);
  g.dims = ps::ivec3(4, 4, 4);
  ps::splat::splat_settings ok;
  ok.support = 1;
  ps::splat::plane_spec pl;
  pl.spacing = real(0.5);
  pl.dims = {4, 4};
  auto grid = [&](auto edit_spec, auto edit_settings, auto edit_source) {
    return [=] {
      ps::splat::grid_spec gs = g;
      ps::splat::splat_settings st = ok;
      ps::splat::particle_source ps_ = src;
      edit_spec(gs);
      edit_settings(st);
      edit_source(ps_);
      (void)ps::splat::splat_to_grid(ps_, {field, 1}, gs, st);
    };
  };
  const auto none = [](auto&) {};
  const std::vector<real> two_masses(2, real(1e-3)), zero_density(3, real(0));
  const std::vector<std::uint8_t> skip2(2, 0);
  const std::vector<bad_case> cases = {
      {"grid spacing zero", grid([](auto& gs) { gs.spacing = 0; }, none, none), "grid_spec.spacing", "= 0 "},
      {"grid dims zero", grid([](auto& gs) { gs.dims = ps::ivec3(4, 0, 4); }, none, none), "grid_spec.dims", "(4, 0, 4)"},
      {"grid origin NaN", grid([](auto& gs) { gs.origin = vec3(qnan, 0, 0); }, none, none), "grid_spec.origin", "nan"},
      {"grid of 8.6e9 nodes", grid([](auto& gs) { gs.dims = ps::ivec3(2048, 2048, 2048); }, none, none), "grid_spec", "8589934592 nodes",
       "at most 2147483648 values"},
      {"support zero",
       grid(
           none, [](auto& st) { st.support = 0; }, none),
       "splat_settings.support", "= 0 "},
      {"support NaN",
       grid(
           none, [](auto& st) { st.support = qnan; }, none),
       "splat_settings.support", "nan"},
      {"min weight negative",
       grid(
           none, [](auto& st) { st.min_weight = -1; }, none),
       "splat_settings.min_weight", "-1"},
      {"plane distance zero",
       grid(
           none, [](auto& st) { st.plane_distance = 0; }, none),
       "splat_settings.plane_distance", "= 0 "},
      {"unknown kernel",
       grid(
           none, [](auto& st) { st.kernel = static_cast<ps::splat::kernel_kind>(7); }, none),
       "splat_settings.kernel", "= 7 "},
      {"masses of the wrong size", grid(none, none, [&](auto& p) { p.masses = two_masses; }), "particle_source.masses.size()", "= 2 "},
      {"densities of zero", grid(none, none, [&](auto& p) { p.densities = zero_density; }), "mass / density", "0 kg/m^3"},
      {"skip of the wrong size", grid(none, none, [&](auto& p) { p.skip = skip2; }), "particle_source.skip.size()", "= 2 "},
      {"uniform volume NaN", grid(none, none, [](auto& p) { p.uniform_volume = qnan; }), "particle_source.uniform_volume", "nan"},
      {"field of the wrong size",
       [&] {
         (void)ps::splat::splat_to_grid(src, {std::span<const real>(field).first(2), 1}, g, ok);
       },
       "field_view.values.size()", "= 2 "},
      {"field of zero components",
       [&] {
         (void)ps::splat::splat_to_grid(src, {field, 0}, g, ok);
       },
       "components", "0"},
      {"plane u axis not unit",
       [&] {
         ps::splat::plane_spec q = pl;
         q.u_axis = vec3(2, 0, 0);
         (void)ps::splat::splat_to_plane(src, {field, 1}, q, ok);
       },
       "plane_spec.u_axis", "length 2", "a unit vector"},
      {"plane axes not orthogonal",
       [&] {
         ps::splat::plane_spec q = pl;
         q.v_axis = vec3(1, 0, 0);
         (void)ps::splat::splat_to_plane(src, {field, 1}, q, ok);
       },
       "plane_spec.v_axis", "u_axis . v_axis = 1"},
      {"plane dims zero",
       [&] {
         ps::splat::plane_spec q = pl;
         q.dims = {0, 4};
         (void)ps::splat::splat_to_plane(src, {field, 1}, q, ok);
       },
       "plane_spec.dims", "(0, 4)"},
  };
  CHECK(bad_input::run<ps::config_error>(cases) == 18);
}

TEST_CASE("bad input: surface and Kubelka-Munk renderers and the ink canvas") {
  const std::vector<vec3> pts{vec3(0, 0, 0), vec3(real(0.01), 0, 0)};
  ps::render::surface_settings ok;
  ok.cell_size = real(0.005);
  ok.particle_radius = real(0.005);
  ok.kernel_radius = real(0.02);
  auto surface = [&](auto edit) {
    return [&pts, ok, edit] {
      ps::render::surface_settings st = ok;
      edit(st);
      (void)ps::render::extract_surface({pts, {}, {}}, st);
    };
  };
  const std::vector<real> radii_bad{real(0.005), qnan};
  ps::render::km_settings km;
  km.pigments = {ps::render::pigments::ultramarine()};
  const std::vector<real> amounts(4, real(1));
  const std::vector<real> paper_inf{real(1), pinf, real(1), real(1)};
  auto render = [&](auto edit) {
    return [km, &amounts, edit] {
      ps::render::km_settings st = km;
      ps::render::km_input in;
      in.width = in.height = 2;
      in.layers = {amounts};
      edit(st, in);
      (void)ps::render::kubelka_munk(in, st);
    };
  };
  auto canvas = [](auto edit) {
    return [edit] {
      ps::ink::canvas_settings st;
      st.width = st.height = 16;
      edit(st);
      ps::ink::canvas c(st);
    };
  };
  ps::ink::canvas_settings cs;
  cs.width = cs.height = 16;
  ps::ink::canvas paper(cs);
  paper.dab(real(8), real(8));
  const std::vector<float> ink_before(paper.ink().begin(), paper.ink().end());
  const std::vector<bad_case> cases = {
      {"surface cell size zero", surface([](auto& st) { st.cell_size = 0; }), "surface_settings.cell_size", "= 0 "},
      {"surface particle radius NaN", surface([](auto& st) { st.particle_radius = qnan; }), "surface_settings.particle_radius", "nan"},
      {"surface kernel radius below particle radius", surface([](auto& st) { st.kernel_radius = real(0.004); }),
       "surface_settings.kernel_radius", "0.004", "particle_radius = 0.005 m"},
      {"surface max nodes 1", surface([](auto& st) { st.max_nodes = 1; }), "surface_settings.max_nodes", "= 1 ", "at least 8"},
      {"surface grid over max nodes", surface([](auto& st) { st.max_nodes = 8; }), "surface_settings.cell_size", "max_nodes"},
      {"surface radius NaN",
       [&] {
         (void)ps::render::extract_surface({pts, {}, radii_bad}, ok);
       },
       "surface_source.radii[1]", "nan"},
      {"surface of no particle", [&] { (void)ps::render::extract_surface({}, ok); }, "surface_source.positions", "no usable particle"},
      {"marching tetrahedra at a NaN level",
       [] {
         ps::splat::grid_spec gs;
         gs.spacing = 1;
         gs.dims = ps::ivec3(2, 2, 2);
         (void)ps::render::marching_tetrahedra(ps::splat::grid3(gs, 1), qnan);
       },
       "marching_tetrahedra iso", "nan", "a finite value"},
      {"marching tetrahedra of a vector field",
       [] {
         ps::splat::grid_spec gs;
         gs.spacing = 1;
         gs.dims = ps::ivec3(2, 2, 2);
         (void)ps::render::marching_tetrahedra(ps::splat::grid3(gs, 3), 0);
       },
       "marching_tetrahedra phi.components()", "= 3 ", "1 value per node"},
      {"km without pigments", render([](auto& st, auto&) { st.pigments.clear(); }), "km_settings.pigments.size()", "= 0 "},
      {"km paper reflectance 2", render([](auto& st, auto&) { st.paper[1] = 2; }), "km_settings.paper[1]", "= 2 ", "[0, 1]"},
      {"km thickness negative", render([](auto& st, auto&) { st.thickness_scale = -1; }), "km_settings.thickness_scale", "-1"},
      {"km pigment K NaN", render([](auto& st, auto&) { st.pigments[0].K[2] = qnan; }), "km_settings.pigments[0].K[2]", "nan"},
      {"km image of zero width", render([](auto&, auto& in) { in.width = 0; }), "km_input.width x height", "0 x 2"},
      {"km layer of the wrong size", render([](auto&, auto& in) { in.height = 3; }), "km_input.layers[0].size()", "= 4 ", "2 * 3 * 1 = 6"},
      {"km paper map of the wrong size", render([&](auto&, auto& in) { in.paper_map = std::span<const real>(amounts).first(3); }),
       "km_input.paper_map.size()", "= 3 "},
      {"km layer amount NaN",
       [&] {
         std::vector<real> a = amounts;
         a[3] = qnan;
         ps::render::km_input in;
         in.width = in.height = 2;
         in.layers = {a};
         (void)ps::render::kubelka_munk(in, km);
       },
       "km_input.layers[0][3] (pixel 3, pigment 0)", "nan", "a finite amount"},
      {"km paper map infinite", render([&](auto&, auto& in) { in.paper_map = paper_inf; }), "km_input.paper_map[1]", "inf"},
      {"to_image of a NaN reflectance",
       [&] {
         std::vector<real> rgb(12, real(0.5));
         rgb[4] = qnan;
         (void)ps::render::to_image(rgb, 2, 2, true);
       },
       "to_image rgb_pixels[4] (pixel (1, 0))", "nan", "a finite reflectance"},
      {"to_image of the wrong size", [] { (void)ps::render::to_image(std::vector<real>(5, real(0.5)), 2, 2, true); },
       "to_image rgb_pixels.size()", "= 5 ", "3 * width * height = 12"},
      {"km from an impossible appearance",
       [] {
         (void)ps::render::km_from_appearance("odd", {real(0.2), real(0.5), real(0.5)}, {real(0.4), real(0.1), real(0.1)});
       },
       "km_from_appearance(odd) channel 0", "over_white = 0.2"},
      {"km unknown pigment", [] { (void)ps::render::pigments::by_name("unobtainium"); }, "pigments::by_name", "unobtainium", "one of:"},
      {"canvas width zero", canvas([](auto& st) { st.width = 0; }), "canvas.width", "= 0 ", "[1, 16384]"},
      {"canvas height 20000", canvas([](auto& st) { st.height = 20000; }), "canvas.height", "20000"},
      {"canvas pixel size zero", canvas([](auto& st) { st.pixel_size = 0; }), "canvas.pixel_size", "= 0 "},
      {"canvas zero u axis", canvas([](auto& st) { st.u_axis = vec3::Zero(); }), "canvas.u_axis", "zero"},
      {"canvas parallel axes", canvas([](auto& st) { st.v_axis = st.u_axis; }), "canvas.v_axis", "parallel to u_axis"},
      {"canvas dab radius tiny", canvas([](auto& st) { st.dab_radius = real(1e-5); }), "canvas.dab_radius", "1e-05"},
      {"canvas texture scale zero", canvas([](auto& st) { st.texture_scale = 0; }), "canvas.texture_scale", "= 0 "},
      {"canvas ink per dab NaN", canvas([](auto& st) { st.ink_per_dab = qnan; }), "canvas.ink_per_dab", "nan"},
      {"dab of NaN scale", [&] { paper.dab(real(8), real(8), qnan); }, "canvas.dab.scale", "nan", "finite"},
      {"dab of infinite scale", [&] { paper.dab(real(8), real(8), pinf); }, "canvas.dab.scale", "inf"},
      {"dab of negative scale", [&] { paper.dab(real(8), real(8), -1); }, "canvas.dab.scale", "-1"},
      {"dab at NaN", [&] { paper.dab(qnan, real(8)); }, "canvas.dab.centre", "nan"},
  };
  const std::vector<bad_case> io_cases = {
      {"canvas png onto a folder", [&] { ps::ink::write_png(fs::temp_directory_path(), paper); }, "cannot open", "Is a directory"},
  };
  CHECK(bad_input::run<ps::config_error>(cases) + bad_input::run<ps::io_error>(io_cases) == 35);
  CHECK(std::vector<float>(paper.ink().begin(), paper.ink().end()) == ink_before);  // rejected dabs left the canvas alone
}
