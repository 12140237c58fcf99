#pragma once
/// @file
/// Exceptions thrown by the library. Physics trouble during a step is never thrown: it is reported
/// through step flags. Exceptions are for bad configuration and failed I/O.
///
/// Without exceptions. The headers never write `throw` themselves but PAINTSPH_THROW, so a translation unit
/// compiled with -fno-exceptions (common in games) includes them. There a config_error the headers raise goes to
/// the error handler (set_error_handler(); the default prints the message to stderr) and the program aborts;
/// simulation_builder::try_build() reports a bad configuration as a value instead, with the same message.

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "paintsph/config.hpp"

/// 1 where the translation unit is compiled with exceptions, 0 with -fno-exceptions.
#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
#define PAINTSPH_EXCEPTIONS 1
#else
#define PAINTSPH_EXCEPTIONS 0
#endif

PAINTSPH_NAMESPACE_BEGIN

/// A setting is out of its valid range. The message names the field, the value and the range.
class config_error : public std::invalid_argument {
 public:
  /// @param field  dotted name of the offending setting, e.g. "fluid_material.rest_density"
  /// @param value  the rejected value, as text
  /// @param valid  the valid range or rule, as text
  config_error(std::string field, std::string value, std::string valid)
      : std::invalid_argument(fmt::format("{} = {} is invalid; expected {}", field, value, valid)), field_(std::move(field)) {}
  /// The dotted name of the offending setting.
  [[nodiscard]] const std::string& field() const noexcept { return field_; }

 private:
  std::string field_;
};

/// Called with the error before the program aborts, where a translation unit built without exceptions raises a
/// config_error (see the file comment). It may log; when it returns, the program aborts.
using error_handler = void (*)(const config_error&);
/// Sets the handler (nullptr: the default, which prints the message to stderr); returns the previous one.
error_handler set_error_handler(error_handler h) noexcept;

namespace detail {
/// Calls the error handler, then std::abort() (src/core/error.cpp).
[[noreturn]] void fail(const config_error& e);

/// Stores `e` in `slot` unless an earlier error is there: the first error of a build is the one reported.
inline void keep_first(std::optional<config_error>& slot, config_error e) {
  if (!slot) slot.emplace(std::move(e));
}

/// Where validate::reject() records the first error while simulation_builder::try_build() validates, instead of
/// raising it (null otherwise). Per thread.
inline std::optional<config_error>*& error_capture() noexcept {
  thread_local std::optional<config_error>* slot = nullptr;
  return slot;
}

/// Raises a config_error: throws it where exceptions are on, and calls fail() where they are off (PAINTSPH_THROW).
struct raise {
  [[noreturn]] void operator<<(const config_error& e) const {
#if PAINTSPH_EXCEPTIONS
    throw e;
#else
    fail(e);
#endif
  }
};
}  // namespace detail

/// Raises the config_error that follows: `PAINTSPH_THROW config_error(field, value, valid);`.
#define PAINTSPH_THROW ::paintsph::detail::raise{} <<

/// A file could not be read or written; the message names the path and the reason.
class io_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

PAINTSPH_NAMESPACE_END
