#include <atomic>
#include <cstdlib>

#include <fmt/format.h>

#include "paintsph/config.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace {
void default_handler(const char* expression, const char* file, int line) {
  fmt::print(stderr, "paintsph: assertion failed: {} ({}:{})\n", expression, file, line);
  std::abort();
}
std::atomic<assert_handler> current_handler{&default_handler};
}  // namespace

assert_handler set_assert_handler(assert_handler handler) noexcept {
  return current_handler.exchange(handler != nullptr ? handler : &default_handler);
}

void assert_failed(const char* expression, const char* file, int line) { current_handler.load()(expression, file, line); }

PAINTSPH_NAMESPACE_END
