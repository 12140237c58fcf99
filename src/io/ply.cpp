#include "paintsph/io/ply.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "file_buffer.hpp"
#include "paintsph/core/error.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace io {

namespace {

constexpr const char* real_type = is_double_precision ? "double" : "float";

void check_skip(const particle_set& set, std::span<const std::uint8_t> skip) {
  if (!skip.empty() && skip.size() != set.size())
    throw config_error("skip.size()", fmt::format("{}", skip.size()), fmt::format("0 or the particle count {}", set.size()));
}

// ---- a small binary PLY reader --------------------------------------------------------------------
enum class ptype { i8, u8, i16, u16, i32, u32, f32, f64 };

struct prop {
  std::string name;
  ptype type = ptype::f32;
  bool list = false;
  ptype count_type = ptype::u8;
};
struct element {
  std::string name;
  std::size_t count = 0;
  std::vector<prop> props;
};

std::size_t size_of(ptype t) {
  switch (t) {
    case ptype::i8:
    case ptype::u8:
      return 1;
    case ptype::i16:
    case ptype::u16:
      return 2;
    case ptype::i32:
    case ptype::u32:
    case ptype::f32:
      return 4;
    case ptype::f64:
      return 8;
  }
  return 0;
}

bool parse_type(const std::string& s, ptype& t) {
  static const std::pair<const char*, ptype> names[] = {
      {"char", ptype::i8},   {"int8", ptype::i8},     {"uchar", ptype::u8},   {"uint8", ptype::u8},
      {"short", ptype::i16}, {"int16", ptype::i16},   {"ushort", ptype::u16}, {"uint16", ptype::u16},
      {"int", ptype::i32},   {"int32", ptype::i32},   {"uint", ptype::u32},   {"uint32", ptype::u32},
      {"float", ptype::f32}, {"float32", ptype::f32}, {"double", ptype::f64}, {"float64", ptype::f64}};
  for (const auto& [n, v] : names)
    if (s == n) {
      t = v;
      return true;
    }
  return false;
}

double value_at(const char* p, ptype t) {
  switch (t) {
    case ptype::i8:
      return static_cast<double>(detail::get<std::int8_t>(p));
    case ptype::u8:
      return static_cast<double>(detail::get<std::uint8_t>(p));
    case ptype::i16:
      return static_cast<double>(detail::get<std::int16_t>(p));
    case ptype::u16:
      return static_cast<double>(detail::get<std::uint16_t>(p));
    case ptype::i32:
      return static_cast<double>(detail::get<std::int32_t>(p));
    case ptype::u32:
      return static_cast<double>(detail::get<std::uint32_t>(p));
    case ptype::f32:
      return static_cast<double>(detail::get<float>(p));
    case ptype::f64:
      return detail::get<double>(p);
  }
  return 0;
}

struct ply_file {
  std::vector<element> elements;
  std::string data;
  std::size_t body = 0;  // offset of the binary body
};

ply_file parse(const std::filesystem::path& path) {
  ply_file f;
  f.data = detail::read_file(path);
  const std::string& d = f.data;
  auto fail = [&](const std::string& why) -> io_error { return io_error(fmt::format("cannot read {}: {}", path.string(), why)); };
  if (d.rfind("ply\n", 0) != 0 && d.rfind("ply\r\n", 0) != 0) throw fail("not a PLY file (no 'ply' magic line)");
  const std::size_t end = d.find("end_header");
  if (end == std::string::npos) throw fail("no end_header in the PLY header");
  const std::size_t nl = d.find('\n', end);
  if (nl == std::string::npos) throw fail("truncated after end_header");
  f.body = nl + 1;
  std::istringstream header(d.substr(0, end));
  std::string line;
  bool format_ok = false;
  while (std::getline(header, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "format") {
      std::string fmt_name, version;
      ls >> fmt_name >> version;
      if (fmt_name != "binary_little_endian") throw fail(fmt::format("format '{}' is not supported (only binary_little_endian)", fmt_name));
      format_ok = true;
    } else if (word == "element") {
      element e;
      long long count = -1;
      ls >> e.name >> count;
      if (!ls || count < 0) throw fail(fmt::format("bad element line '{}'", line));
      e.count = static_cast<std::size_t>(count);
      f.elements.push_back(std::move(e));
    } else if (word == "property") {
      if (f.elements.empty()) throw fail("property before any element");
      prop p;
      std::string t;
      ls >> t;
      if (t == "list") {
        std::string ct, it;
        ls >> ct >> it >> p.name;
        p.list = true;
        if (!parse_type(ct, p.count_type) || !parse_type(it, p.type)) throw fail(fmt::format("bad list property '{}'", line));
      } else {
        ls >> p.name;
        if (!parse_type(t, p.type)) throw fail(fmt::format("unknown property type '{}'", t));
      }
      f.elements.back().props.push_back(std::move(p));
    }
  }
  if (!format_ok) throw fail("no format line in the PLY header");
  // Every row takes at least its fixed-size properties and list counts: a header that claims more rows than
  // the file can hold is rejected here, before a reader sizes its arrays by the claimed count.
  const double body = static_cast<double>(d.size() - f.body);
  double needed = 0;
  for (const element& e : f.elements) {
    std::size_t row = 0;
    for (const prop& p : e.props) row += p.list ? size_of(p.count_type) : size_of(p.type);
    needed += static_cast<double>(e.count) * static_cast<double>(row);
    if (needed > body)
      throw fail(fmt::format(
          "truncated or a bad header: it claims {} '{}' rows of at least {} bytes each, more than the {} bytes after the header", e.count,
          e.name, row, d.size() - f.body));
  }
  return f;
}

// Walks the rows of element e starting at offset `pos`; calls row(ptr_to_each_prop_value...) via a callback
// that receives, per property, a pointer to its (first) value and, for lists, the item count.
template <class F>
std::size_t walk(const ply_file& f, const element& e, std::size_t pos, const std::filesystem::path& path, F&& on_prop) {
  const std::size_t n = f.data.size();
  // Rows without properties take no bytes, so the file-size check in parse() cannot bound their count: walking
  // "element edge 1000000000000000000" one empty row at a time would hang. Nothing is read from them anyway.
  if (e.props.empty()) return pos;
  std::vector<const char*> at(e.props.size());
  std::vector<std::size_t> counts(e.props.size());
  for (std::size_t r = 0; r < e.count; ++r) {
    for (std::size_t k = 0; k < e.props.size(); ++k) {
      const prop& p = e.props[k];
      std::size_t items = 1;
      if (p.list) {
        if (pos + size_of(p.count_type) > n)
          throw io_error(fmt::format("cannot read {}: truncated in element '{}' row {}", path.string(), e.name, r));
        const double c = value_at(f.data.data() + pos, p.count_type);
        // Quiet comparisons (isgreaterequal, isless): a NaN read from the file must not raise FE_INVALID.
        if (!std::isgreaterequal(c, 0.0))
          throw io_error(
              fmt::format("cannot read {}: negative or non-finite list length in element '{}' row {}", path.string(), e.name, r));
        if (!(c <= static_cast<double>(n)) || c != std::floor(c))
          throw io_error(
              fmt::format("cannot read {}: list length {} in element '{}' row {} is not a whole number of items the file can hold",
                          path.string(), c, e.name, r));
        items = static_cast<std::size_t>(c);
        pos += size_of(p.count_type);
      }
      if (pos + items * size_of(p.type) > n)
        throw io_error(fmt::format("cannot read {}: truncated in element '{}' row {}", path.string(), e.name, r));
      at[k] = f.data.data() + pos;
      counts[k] = items;
      pos += items * size_of(p.type);
    }
    on_prop(r, at, counts);
  }
  return pos;
}

int find_prop(const element& e, std::string_view name) {
  for (std::size_t k = 0; k < e.props.size(); ++k)
    if (e.props[k].name == name && !e.props[k].list) return static_cast<int>(k);
  return -1;
}

// A real attribute read from the file must be finite and within the range of the library's scalar type (a double
// of 1e300 read into a float build would become inf): NaN or inf positions would poison a simulation silently.
real finite_real(double v, const std::filesystem::path& path, const element& e, std::size_t row, const prop& p) {
  constexpr double hi = static_cast<double>(std::numeric_limits<real>::max());
  if (!(std::isfinite(v) && std::fabs(v) <= hi))
    throw io_error(fmt::format("cannot read {}: {} {} has {} = {}, expected a finite number of magnitude at most {:.7g}", path.string(),
                               e.name, row, p.name, v, hi));
  return static_cast<real>(v);
}

}  // namespace

void write_particles_ply(const std::filesystem::path& path, const particle_set& set, const particle_fields& fields,
                         std::span<const std::uint8_t> skip) {
  check_skip(set, skip);
  std::size_t n = 0;
  for (std::size_t i = 0; i < set.size(); ++i) n += skip.empty() || skip[i] == 0 ? 1 : 0;
  const std::size_t K = set.pigment_count();
  std::string out = fmt::format("ply\nformat binary_little_endian 1.0\ncomment paintsph particles\nelement vertex {}\n", n);
  for (const char* c : {"x", "y", "z"}) out += fmt::format("property {} {}\n", real_type, c);
  if (fields.velocity)
    for (const char* c : {"vx", "vy", "vz"}) out += fmt::format("property {} {}\n", real_type, c);
  if (fields.density) out += fmt::format("property {} density\n", real_type);
  if (fields.pressure) out += fmt::format("property {} pressure\n", real_type);
  if (fields.concentrations)
    for (std::size_t k = 0; k < K; ++k) out += fmt::format("property {} c{}\n", real_type, k);
  if (fields.material) out += "property ushort material\n";
  if (fields.id) out += "property uint id\n";
  out += "end_header\n";
  const std::size_t rec = sizeof(real) * (3 + (fields.velocity ? 3 : 0) + (fields.density ? 1 : 0) + (fields.pressure ? 1 : 0) +
                                          (fields.concentrations ? K : 0)) +
                          (fields.material ? 2 : 0) + (fields.id ? 4 : 0);
  out.reserve(out.size() + rec * n);
  for (std::size_t i = 0; i < set.size(); ++i) {
    if (!skip.empty() && skip[i] != 0) continue;
    const vec3& x = set.positions()[i];
    for (int a = 0; a < 3; ++a) detail::put(out, x[a]);
    if (fields.velocity)
      for (int a = 0; a < 3; ++a) detail::put(out, set.velocities()[i][a]);
    if (fields.density) detail::put(out, set.densities()[i]);
    if (fields.pressure) detail::put(out, set.pressures()[i]);
    if (fields.concentrations)
      for (real c : set.concentration(i)) detail::put(out, c);
    if (fields.material) detail::put(out, set.materials()[i]);
    if (fields.id) detail::put(out, set.ids()[i]);
  }
  detail::write_file(path, out);
}

particle_table read_particles_ply(const std::filesystem::path& path) {
  const ply_file f = parse(path);
  particle_table t;
  std::size_t pos = f.body;
  for (const element& e : f.elements) {
    if (e.name != "vertex") {
      pos = walk(f, e, pos, path, [](std::size_t, const auto&, const auto&) {});
      continue;
    }
    const int x = find_prop(e, "x"), y = find_prop(e, "y"), z = find_prop(e, "z");
    if (x < 0 || y < 0 || z < 0) throw io_error(fmt::format("cannot read {}: the vertex element has no x, y, z properties", path.string()));
    const int vx = find_prop(e, "vx"), vy = find_prop(e, "vy"), vz = find_prop(e, "vz");
    const int rho = find_prop(e, "density"), p = find_prop(e, "pressure"), mat = find_prop(e, "material"), id = find_prop(e, "id");
    std::vector<int> conc;
    while (true) {
      const int c = find_prop(e, fmt::format("c{}", conc.size()));
      if (c < 0) break;
      conc.push_back(c);
    }
    const bool has_v = vx >= 0 && vy >= 0 && vz >= 0;
    t.pigments = conc.size();
    t.positions.resize(e.count);
    if (has_v) t.velocities.resize(e.count);
    if (rho >= 0) t.densities.resize(e.count);
    if (p >= 0) t.pressures.resize(e.count);
    if (mat >= 0) t.materials.resize(e.count);
    if (id >= 0) t.ids.resize(e.count);
    t.concentrations.resize(e.count * conc.size());
    auto val = [&](const std::vector<const char*>& at, int k) {
      return value_at(at[static_cast<std::size_t>(k)], e.props[static_cast<std::size_t>(k)].type);
    };
    auto num = [&](const std::vector<const char*>& at, int k, std::size_t r) {
      return finite_real(val(at, k), path, e, r, e.props[static_cast<std::size_t>(k)]);
    };
    // An integer attribute stored in any type must be a whole number in [0, hi] before it is converted.
    auto whole = [&](double v, double hi, const char* what, std::size_t r) {
      if (!(std::isgreaterequal(v, 0.0) && std::islessequal(v, hi)) || v != std::floor(v))
        throw io_error(
            fmt::format("cannot read {}: vertex {} has {} {}, expected a whole number in [0, {}]", path.string(), r, what, v, hi));
      return v;
    };
    pos = walk(f, e, pos, path, [&](std::size_t r, const std::vector<const char*>& at, const std::vector<std::size_t>&) {
      t.positions[r] = vec3(num(at, x, r), num(at, y, r), num(at, z, r));
      if (has_v) t.velocities[r] = vec3(num(at, vx, r), num(at, vy, r), num(at, vz, r));
      if (rho >= 0) t.densities[r] = num(at, rho, r);
      if (p >= 0) t.pressures[r] = num(at, p, r);
      if (mat >= 0) t.materials[r] = static_cast<std::uint16_t>(whole(val(at, mat), 65535, "material", r));
      if (id >= 0) t.ids[r] = static_cast<std::uint32_t>(whole(val(at, id), 4294967295.0, "id", r));
      for (std::size_t k = 0; k < conc.size(); ++k) t.concentrations[r * conc.size() + k] = num(at, conc[k], r);
    });
    return t;
  }
  throw io_error(fmt::format("cannot read {}: no vertex element", path.string()));
}

void write_mesh_ply(const std::filesystem::path& path, const render::triangle_mesh& mesh) {
  const bool normals = !mesh.normals.empty();
  if (normals && mesh.normals.size() != mesh.positions.size())
    throw config_error("triangle_mesh.normals.size()", fmt::format("{}", mesh.normals.size()),
                       fmt::format("0 or positions.size() = {}", mesh.positions.size()));
  std::string out = fmt::format("ply\nformat binary_little_endian 1.0\ncomment paintsph mesh\nelement vertex {}\n", mesh.positions.size());
  for (const char* c : {"x", "y", "z"}) out += fmt::format("property {} {}\n", real_type, c);
  if (normals)
    for (const char* c : {"nx", "ny", "nz"}) out += fmt::format("property {} {}\n", real_type, c);
  out += fmt::format("element face {}\nproperty list uchar uint vertex_indices\nend_header\n", mesh.triangles.size());
  out.reserve(out.size() + mesh.positions.size() * sizeof(real) * (normals ? 6 : 3) + mesh.triangles.size() * 13);
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    for (int a = 0; a < 3; ++a) detail::put(out, mesh.positions[v][a]);
    if (normals)
      for (int a = 0; a < 3; ++a) detail::put(out, mesh.normals[v][a]);
  }
  for (const auto& t : mesh.triangles) {
    detail::put(out, std::uint8_t{3});
    for (auto i : t) detail::put(out, i);
  }
  detail::write_file(path, out);
}

render::triangle_mesh read_mesh_ply(const std::filesystem::path& path) {
  const ply_file f = parse(path);
  render::triangle_mesh m;
  std::size_t pos = f.body;
  bool have_vertices = false;
  for (const element& e : f.elements) {
    if (e.name == "vertex") {
      // A second vertex element would resize the positions and leave normals (and face indices) of the first.
      if (have_vertices) throw io_error(fmt::format("cannot read {}: more than one vertex element", path.string()));
      const int x = find_prop(e, "x"), y = find_prop(e, "y"), z = find_prop(e, "z");
      if (x < 0 || y < 0 || z < 0)
        throw io_error(fmt::format("cannot read {}: the vertex element has no x, y, z properties", path.string()));
      const int nx = find_prop(e, "nx"), ny = find_prop(e, "ny"), nz = find_prop(e, "nz");
      const bool has_n = nx >= 0 && ny >= 0 && nz >= 0;
      m.positions.resize(e.count);
      if (has_n) m.normals.resize(e.count);
      auto num = [&](const std::vector<const char*>& at, int k, std::size_t r) {
        const prop& pk = e.props[static_cast<std::size_t>(k)];
        return finite_real(value_at(at[static_cast<std::size_t>(k)], pk.type), path, e, r, pk);
      };
      pos = walk(f, e, pos, path, [&](std::size_t r, const std::vector<const char*>& at, const std::vector<std::size_t>&) {
        m.positions[r] = vec3(num(at, x, r), num(at, y, r), num(at, z, r));
        if (has_n) m.normals[r] = vec3(num(at, nx, r), num(at, ny, r), num(at, nz, r));
      });
      have_vertices = true;
    } else if (e.name == "face") {
      int li = -1;
      for (std::size_t k = 0; k < e.props.size(); ++k)
        if (e.props[k].list && (e.props[k].name == "vertex_indices" || e.props[k].name == "vertex_index")) li = static_cast<int>(k);
      if (li < 0) throw io_error(fmt::format("cannot read {}: the face element has no vertex_indices list", path.string()));
      const ptype it = e.props[static_cast<std::size_t>(li)].type;
      const std::size_t isz = size_of(it);
      m.triangles.reserve(e.count);
      pos = walk(f, e, pos, path, [&](std::size_t r, const std::vector<const char*>& at, const std::vector<std::size_t>& counts) {
        const std::size_t n = counts[static_cast<std::size_t>(li)];
        const char* p = at[static_cast<std::size_t>(li)];
        if (n < 3) throw io_error(fmt::format("cannot read {}: face {} has {} vertices", path.string(), r, n));
        auto idx = [&](std::size_t k) {
          const double v = value_at(p + k * isz, it);
          if (std::isless(v, 0.0)) throw io_error(fmt::format("cannot read {}: face {} has a negative vertex index", path.string(), r));
          if (!std::isless(v, 4294967296.0) || v != std::floor(v))
            throw io_error(
                fmt::format("cannot read {}: face {} has vertex index {}, expected a whole number below 2^32", path.string(), r, v));
          return static_cast<std::uint32_t>(v);
        };
        for (std::size_t k = 1; k + 1 < n; ++k) m.triangles.push_back({idx(0), idx(k), idx(k + 1)});
      });
    } else {
      pos = walk(f, e, pos, path, [](std::size_t, const auto&, const auto&) {});
    }
  }
  if (!have_vertices) throw io_error(fmt::format("cannot read {}: no vertex element", path.string()));
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (auto i : m.triangles[t])
      if (i >= m.positions.size())
        throw io_error(fmt::format("cannot read {}: face {} uses vertex {} of {}", path.string(), t, i, m.positions.size()));
  return m;
}

}  // namespace io

PAINTSPH_NAMESPACE_END
