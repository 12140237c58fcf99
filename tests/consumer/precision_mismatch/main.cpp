// A program that claims the other precision than the library it links. Built as `matched` it must
// link and run; built as `mismatched` (PAINTSPH_FLIP_PRECISION) it must fail to link, because the
// precision is part of the inline namespace (paintsph::v0_float / paintsph::v0_double).
#ifdef PAINTSPH_FLIP_PRECISION
// The paintsph::paintsph target defines PAINTSPH_DOUBLE on the command line; override it here, as a
// user who sets it by hand would.
#if PAINTSPH_DOUBLE
#undef PAINTSPH_DOUBLE
#define PAINTSPH_DOUBLE 0
#else
#undef PAINTSPH_DOUBLE
#define PAINTSPH_DOUBLE 1
#endif
#endif

#include <cstdio>
#include <vector>

// Only the two headers it needs (not the umbrella header), to keep this test quick.
#include <paintsph/core/image_mask.hpp>
#include <paintsph/neighbor/uniform_grid.hpp>

namespace ps = paintsph;

int main(int argc, char**) {
  // Non-inline library functions whose signatures mention paintsph::real or live in the namespace.
  std::vector<ps::vec3> x{ps::vec3::Zero(), ps::vec3::Constant(ps::real(0.1))};
  ps::neighbor::uniform_grid grid;
  grid.index(x, ps::real(0.5), ps::aabb{ps::vec3::Zero(), ps::vec3::Constant(ps::real(1))});
  ps::neighbor::neighbor_lists lists;
  grid.build_self_lists(lists);
  if (argc > 5)
    std::printf("%zu\n", ps::shapes::image_mask_count(ps::image(1, 1, ps::rgba8{0, 0, 0, 255}), ps::shapes::image_mask_settings{}));
  std::printf("%s precision program linked: %zu pairs\n", ps::is_double_precision ? "double" : "float", lists.pairs());
  return lists.pairs() == 2 ? 0 : 1;
}
