// Floating-point traps for every test program: an invalid operation or a division by zero in library code
// fails the test at once (SIGFPE, which Catch2 reports as a fatal error in the running test case). They are
// switched on by a static initializer, before main(), so the test programs can use Catch2's own main: the
// prebuilt Catch2::Catch2WithMain of Debian's catch2 package where it exists, else catch_main.cpp. Threads
// started later (oneTBB's workers) inherit the floating-point environment.
#include <cfenv>  // first: it defines __GLIBC__, which the test below needs

#if defined(__GLIBC__) && (defined(__x86_64__) || defined(__i386__))
namespace {
const bool paintsph_fe_traps_enabled = [] {
  feenableexcept(FE_INVALID | FE_DIVBYZERO);
  return true;
}();
}  // namespace
#endif
