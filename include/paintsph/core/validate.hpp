#pragma once
/// @file
/// Helpers that settings structs use to reject bad values with a config_error naming field, value and range.

#include <cmath>
#include <string_view>

#include "paintsph/core/error.hpp"
#include "paintsph/core/vec.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace validate {

/// Raises `e` (PAINTSPH_THROW), or, while simulation_builder::try_build() validates (detail::error_capture()),
/// records it if it is the first and returns: every check in a validate() function goes through here.
inline void reject(config_error e) {
  if (auto* slot = detail::error_capture()) {
    detail::keep_first(*slot, std::move(e));
    return;
  }
  PAINTSPH_THROW e;
}

/// Rejects (reject()) unless lo <= value <= hi and value is finite.
template <class T>
void in_range(std::string_view field, T value, T lo, T hi) {
  if (!(std::isfinite(static_cast<double>(value)) && value >= lo && value <= hi)) {
    reject(config_error(std::string(field), fmt::format("{}", value), fmt::format("a finite value in [{}, {}]", lo, hi)));
  }
}

/// Rejects (reject()) unless value > 0 and finite.
template <class T>
void positive(std::string_view field, T value) {
  if (!(std::isfinite(static_cast<double>(value)) && value > T(0))) {
    reject(config_error(std::string(field), fmt::format("{}", value), "a finite value > 0"));
  }
}

/// Rejects (reject()) unless value >= 0 and finite.
template <class T>
void non_negative(std::string_view field, T value) {
  if (!(std::isfinite(static_cast<double>(value)) && value >= T(0))) {
    reject(config_error(std::string(field), fmt::format("{}", value), "a finite value >= 0"));
  }
}

/// Rejects (reject()) unless every component is finite.
inline void finite(std::string_view field, const vec3& v) {
  if (!all_finite(v)) {
    reject(config_error(std::string(field), fmt::format("({}, {}, {})", v.x(), v.y(), v.z()), "finite components"));
  }
}

}  // namespace validate

PAINTSPH_NAMESPACE_END
