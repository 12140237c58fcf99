// The one Catch2 main shared by every test program. Floating-point traps are on where the platform
// has them, so an invalid operation or a division by zero in library code fails the test at once.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#if defined(__GLIBC__) && (defined(__x86_64__) || defined(__i386__))
#include <cfenv>
#define PAINTSPH_HAVE_FE_TRAPS 1
#endif

int main(int argc, char* argv[]) {
#ifdef PAINTSPH_HAVE_FE_TRAPS
  feenableexcept(FE_INVALID | FE_DIVBYZERO);
#endif
  return Catch::Session().run(argc, argv);
}
