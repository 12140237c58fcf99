// Fills a box with jittered particles, builds the neighbour grid and writes a PNG of a slice in which
// each particle is coloured by its neighbour count.
//   grid_demo [output.png]
#include <algorithm>
#include <random>

#include <fmt/format.h>

#include <paintsph/output.hpp>

namespace ps = paintsph;
using ps::real;

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : "out/grid_demo.png";
  const real spacing = real(0.01), h = 2 * spacing;
  const int n = 60;
  std::mt19937 rng(1);
  std::uniform_real_distribution<real> jitter(real(-0.2) * spacing, real(0.2) * spacing);
  std::vector<ps::vec3> x;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        // Drop a sphere of particles in the middle so the counts vary.
        const ps::vec3 p = (ps::vec3(real(i), real(j), real(k)) + ps::vec3::Constant(real(0.5))) * spacing;
        if ((p - ps::vec3(real(0.3), real(0.3), real(0.3))).norm() < real(0.12) && (i + j) % 2 == 0) continue;
        x.push_back(p + ps::vec3(jitter(rng), jitter(rng), jitter(rng)));
      }
  ps::neighbor::uniform_grid grid;
  grid.index(x, h, ps::aabb{ps::vec3::Zero(), ps::vec3::Constant(spacing * n)});
  ps::neighbor::neighbor_lists lists;
  grid.build_self_lists(lists);

  const int px = 8;  // pixels per particle spacing
  ps::image img(static_cast<std::size_t>(n * px), static_cast<std::size_t>(n * px), ps::rgba8{255, 255, 255, 255});
  std::size_t max_count = 1;
  for (std::size_t i = 0; i < x.size(); ++i) max_count = std::max(max_count, lists.of(i).size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (std::abs(x[i].z() - real(0.3)) > spacing / 2) continue;  // the slice z = 0.3 m
    const auto c = ps::colormap(static_cast<double>(lists.of(i).size()) / static_cast<double>(max_count));
    const int cx = static_cast<int>(x[i].x() / spacing * px), cy = static_cast<int>((spacing * n - x[i].y()) / spacing * px);
    for (int dy = -2; dy <= 2; ++dy)
      for (int dx = -2; dx <= 2; ++dx) {
        const int u = cx + dx, v = cy + dy;
        if (u >= 0 && v >= 0 && u < n * px && v < n * px) img.at(static_cast<std::size_t>(u), static_cast<std::size_t>(v)) = c;
      }
  }
  ps::io::write_png(out, img);
  fmt::print("grid_demo: {} particles, {} neighbour pairs ({:.1f} per particle)\n", x.size(), lists.pairs(),
             static_cast<double>(lists.pairs()) / static_cast<double>(x.size()));
  fmt::print("wrote {}\n", out);
  return 0;
}
