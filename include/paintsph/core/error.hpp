#pragma once
/// @file
/// Exceptions thrown by the library. Physics trouble during a step is never thrown: it is reported
/// through step flags. Exceptions are for bad configuration and failed I/O.

#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "paintsph/config.hpp"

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

/// A file could not be read or written; the message names the path and the reason.
class io_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

PAINTSPH_NAMESPACE_END
