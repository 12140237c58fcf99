// Compiled with -fno-exceptions (tests/consumer/no_exceptions/CMakeLists.txt): the whole API's headers compile,
// try_build() reports a bad configuration as a value, a good one builds and steps, and (with --abort) an error
// raised by build() reaches the error handler and the program aborts.
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <paintsph/paintsph.hpp>

#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
#error "this program must be compiled with -fno-exceptions"
#endif

namespace ps = paintsph;

namespace {
ps::simulation_builder<> scene(ps::real spacing) {
  ps::simulation_builder<> b;
  b.spacing(spacing)
      .add_wall(ps::shapes::box(ps::vec3(-0.1F, -0.03F, -0.1F), ps::vec3(0.1F, 0, 0.1F)))
      .add_fluid(ps::fluid_material{}, ps::shapes::box(ps::vec3(-0.05F, 0, -0.05F), ps::vec3(0.05F, 0.05F, 0.05F)));
  return b;
}

void report(const ps::config_error& e) { std::fprintf(stderr, "handler: %s (field %s)\n", e.what(), e.field().c_str()); }
}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--abort") == 0) {
    (void)ps::set_error_handler(&report);
    (void)scene(-1).build();  // raises: the handler prints, then the program aborts
    std::puts("not reached");
    return 0;
  }
  auto bad = scene(-1).try_build();
  if (bad || !bad.error || bad.error->field() != "settings.spacing") {
    std::puts("FAIL: try_build() accepted a negative spacing or named another field");
    return 1;
  }
  std::printf("try_build() refused: %s\n", bad.error->what());
  auto good = scene(0.01F).try_build();
  if (!good) {
    std::printf("FAIL: try_build() refused a valid scene: %s\n", good.error->what());
    return 1;
  }
  ps::simulation& sim = *good.simulation;
  for (int f = 0; f < 5; ++f) {
    const ps::step_report r = sim.advance(1.0 / 60);
    if (r.any_flag()) {
      std::puts("FAIL: a flagged frame");
      return 1;
    }
  }
  std::printf("built %zu particles and stepped 5 frames to t = %.4f s without exceptions\n", sim.particles().size(), sim.time());
  return 0;
}
