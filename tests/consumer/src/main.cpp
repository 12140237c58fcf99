// A user's program: only the public umbrella header and the paintsph::paintsph target.
// Prints the version it was compiled against, then indexes a small lattice in a uniform grid and checks
// the neighbour counts against the exact answer, so the test proves the library links and works.
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <paintsph/paintsph.hpp>

namespace ps = paintsph;

int main() {
  std::printf("paintsph %d.%d.%d (%s precision)\n", PAINTSPH_VERSION_MAJOR, PAINTSPH_VERSION_MINOR, PAINTSPH_VERSION_PATCH,
              ps::is_double_precision ? "double" : "float");

  // A 4 x 4 x 4 lattice with spacing 1 m, search radius 1.5 m: a point's neighbours are the lattice points
  // at distance 1 (face) and sqrt(2) (edge), not sqrt(3) (corner). The sum over the lattice is exact.
  const int n = 4;
  std::vector<ps::vec3> x;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) x.emplace_back(ps::real(i) + ps::real(0.5), ps::real(j) + ps::real(0.5), ps::real(k) + ps::real(0.5));

  ps::neighbor::uniform_grid grid;
  const ps::neighbor::index_stats stats = grid.index(x, ps::real(1.5), ps::aabb{ps::vec3::Zero(), ps::vec3::Constant(ps::real(n))});
  ps::neighbor::neighbor_lists lists;
  grid.build_self_lists(lists);

  // Pairs along one axis: n*n lines of n-1 pairs; three axes, both directions -> face neighbours.
  // Edge neighbours: for each of the 3 planes, n lines of (n-1)^2 * 2 diagonal pairs, both directions.
  const std::size_t face = 2 * 3 * n * n * (n - 1);
  const std::size_t edge = 2 * 3 * n * 2 * (n - 1) * (n - 1);
  const std::size_t expected = face + edge;
  const std::size_t centre = static_cast<std::size_t>(1 + n * (1 + n * 1));  // an interior point: 6 + 12 neighbours
  std::printf("%zu points, %zu neighbour pairs (expected %zu), interior point has %zu neighbours (expected 18)\n", x.size(), lists.pairs(),
              expected, lists.of(centre).size());
  if (stats.outside != 0 || stats.non_finite != 0 || lists.queries() != x.size() || lists.pairs() != expected ||
      lists.of(centre).size() != 18) {
    std::printf("FAILED: unexpected neighbour counts\n");
    return EXIT_FAILURE;
  }
  std::printf("consumer OK\n");
  return EXIT_SUCCESS;
}
