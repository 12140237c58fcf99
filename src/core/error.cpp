#include "paintsph/core/error.hpp"

#include <atomic>
#include <cstdio>
#include <cstdlib>

#include <fmt/format.h>

PAINTSPH_NAMESPACE_BEGIN

namespace {
void default_handler(const config_error& e) { fmt::print(stderr, "paintsph: {}\n", e.what()); }
std::atomic<error_handler> current_handler{&default_handler};
}  // namespace

error_handler set_error_handler(error_handler h) noexcept { return current_handler.exchange(h != nullptr ? h : &default_handler); }

namespace detail {
void fail(const config_error& e) {
  current_handler.load()(e);
  std::fflush(stderr);
  std::abort();
}
}  // namespace detail

PAINTSPH_NAMESPACE_END
