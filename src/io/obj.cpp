#include "paintsph/io/obj.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "file_buffer.hpp"
#include "paintsph/core/error.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace io {

namespace {
constexpr int digits = std::numeric_limits<real>::max_digits10;  // enough to read back the same value

// Parses a real from s at pos (skipping blanks). Uses strtod on a copy, as from_chars for floating point
// may be missing in older standard libraries.
bool next_real(std::string_view s, std::size_t& pos, double& v) {
  while (pos < s.size() && (s[pos] == ' ' || s[pos] == '\t')) ++pos;
  if (pos >= s.size()) return false;
  std::size_t end = pos;
  while (end < s.size() && s[end] != ' ' && s[end] != '\t') ++end;
  const std::string tok(s.substr(pos, end - pos));
  char* stop = nullptr;
  v = std::strtod(tok.c_str(), &stop);
  if (stop == tok.c_str() || *stop != '\0') return false;
  pos = end;
  return true;
}
}  // namespace

void write_obj(const std::filesystem::path& path, const render::triangle_mesh& mesh) {
  const bool normals = !mesh.normals.empty();
  if (normals && mesh.normals.size() != mesh.positions.size())
    throw config_error("triangle_mesh.normals.size()", fmt::format("{}", mesh.normals.size()),
                       fmt::format("0 or positions.size() = {}", mesh.positions.size()));
  fmt::memory_buffer out;
  fmt::format_to(std::back_inserter(out), "# paintsph mesh: {} vertices, {} triangles\n", mesh.positions.size(), mesh.triangles.size());
  for (const auto& p : mesh.positions)
    fmt::format_to(std::back_inserter(out), "v {:.{}g} {:.{}g} {:.{}g}\n", p.x(), digits, p.y(), digits, p.z(), digits);
  if (normals)
    for (const auto& n : mesh.normals)
      fmt::format_to(std::back_inserter(out), "vn {:.{}g} {:.{}g} {:.{}g}\n", n.x(), digits, n.y(), digits, n.z(), digits);
  for (const auto& t : mesh.triangles) {
    if (normals) {
      fmt::format_to(std::back_inserter(out), "f {0}//{0} {1}//{1} {2}//{2}\n", t[0] + 1ull, t[1] + 1ull, t[2] + 1ull);
    } else {
      fmt::format_to(std::back_inserter(out), "f {} {} {}\n", t[0] + 1ull, t[1] + 1ull, t[2] + 1ull);
    }
  }
  detail::write_file(path, std::string_view(out.data(), out.size()));
}

render::triangle_mesh read_obj(const std::filesystem::path& path) {
  const std::string data = detail::read_file(path);
  render::triangle_mesh m;
  std::vector<vec3> vn;
  std::vector<long long> vertex_normal;  // normal index of each vertex, -1 none, -2 conflicting
  bool normals_ok = true;
  std::size_t line_no = 0, pos = 0;
  auto fail = [&](const std::string& why) { return io_error(fmt::format("cannot read {}: line {}: {}", path.string(), line_no, why)); };
  while (pos < data.size()) {
    std::size_t end = data.find('\n', pos);
    if (end == std::string::npos) end = data.size();
    std::string_view line(data.data() + pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    std::size_t p = 0;
    while (p < line.size() && (line[p] == ' ' || line[p] == '\t')) ++p;
    if (p >= line.size() || line[p] == '#') continue;
    std::size_t q = p;
    while (q < line.size() && line[q] != ' ' && line[q] != '\t') ++q;
    const std::string_view key = line.substr(p, q - p);
    if (key == "v" || key == "vn") {
      double c[3];
      for (double& x : c)
        if (!next_real(line, q, x)) throw fail(fmt::format("'{}' needs three numbers", key));
      // strtod reads "nan", "inf" and 1e400 (as inf); a NaN or inf vertex would poison whatever uses the mesh.
      constexpr double hi = static_cast<double>(std::numeric_limits<real>::max());
      for (int a = 0; a < 3; ++a)
        if (!(std::isfinite(c[a]) && std::fabs(c[a]) <= hi))
          throw fail(fmt::format("'{}' has {} = {}, expected a finite number of magnitude at most {:.7g}", key, "xyz"[a], c[a], hi));
      const vec3 v(static_cast<real>(c[0]), static_cast<real>(c[1]), static_cast<real>(c[2]));
      if (key == "v") {
        m.positions.push_back(v);
        vertex_normal.push_back(-1);
      } else {
        vn.push_back(v);
      }
    } else if (key == "f") {
      std::vector<std::uint32_t> idx;
      while (true) {
        while (q < line.size() && (line[q] == ' ' || line[q] == '\t')) ++q;
        if (q >= line.size()) break;
        std::size_t e = q;
        while (e < line.size() && line[e] != ' ' && line[e] != '\t') ++e;
        const std::string_view tok = line.substr(q, e - q);
        q = e;
        // a, a/t, a//n, a/t/n
        long long parts[3] = {0, 0, 0};
        bool has[3] = {false, false, false};
        std::size_t s = 0;
        for (int k = 0; k < 3 && s <= tok.size(); ++k) {
          std::size_t slash = tok.find('/', s);
          if (slash == std::string_view::npos) slash = tok.size();
          if (slash > s) {
            const auto r = std::from_chars(tok.data() + s, tok.data() + slash, parts[k]);
            if (r.ec != std::errc() || r.ptr != tok.data() + slash) throw fail(fmt::format("bad face index '{}'", tok));
            has[k] = true;
          }
          s = slash + 1;
          if (slash == tok.size()) break;
        }
        if (!has[0]) throw fail(fmt::format("face corner '{}' has no vertex index", tok));
        auto resolve = [&](long long i, std::size_t count, const char* what) {
          const long long r = i < 0 ? static_cast<long long>(count) + i : i - 1;
          if (i == 0 || r < 0 || r >= static_cast<long long>(count))
            throw fail(fmt::format("{} index {} out of range (have {})", what, i, count));
          return r;
        };
        const long long v = resolve(parts[0], m.positions.size(), "vertex");
        if (has[2]) {
          const long long n = resolve(parts[2], vn.size(), "normal");
          auto& slot = vertex_normal[static_cast<std::size_t>(v)];
          if (slot == -1)
            slot = n;
          else if (slot != n)
            normals_ok = false;
        } else {
          normals_ok = false;
        }
        idx.push_back(static_cast<std::uint32_t>(v));
      }
      if (idx.size() < 3) throw fail("a face needs at least three vertices");
      for (std::size_t k = 1; k + 1 < idx.size(); ++k) m.triangles.push_back({idx[0], idx[k], idx[k + 1]});
    }
  }
  if (normals_ok && !vn.empty()) {
    m.normals.resize(m.positions.size());
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
      if (vertex_normal[v] < 0) {
        normals_ok = false;
        break;
      }
      m.normals[v] = vn[static_cast<std::size_t>(vertex_normal[v])];
    }
    if (!normals_ok) m.normals.clear();
  }
  return m;
}

}  // namespace io

PAINTSPH_NAMESPACE_END
