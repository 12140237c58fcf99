#pragma once
/// @file
/// Helpers that settings structs use to reject bad values with a config_error naming field, value and range.

#include <cmath>
#include <string_view>

#include "paintsph/core/error.hpp"
#include "paintsph/core/vec.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace validate {

/// Throws unless lo <= value <= hi and value is finite.
template <class T>
void in_range(std::string_view field, T value, T lo, T hi) {
  if (!(std::isfinite(static_cast<double>(value)) && value >= lo && value <= hi)) {
    throw config_error(std::string(field), fmt::format("{}", value), fmt::format("a finite value in [{}, {}]", lo, hi));
  }
}

/// Throws unless value > 0 and finite.
template <class T>
void positive(std::string_view field, T value) {
  if (!(std::isfinite(static_cast<double>(value)) && value > T(0))) {
    throw config_error(std::string(field), fmt::format("{}", value), "a finite value > 0");
  }
}

/// Throws unless value >= 0 and finite.
template <class T>
void non_negative(std::string_view field, T value) {
  if (!(std::isfinite(static_cast<double>(value)) && value >= T(0))) {
    throw config_error(std::string(field), fmt::format("{}", value), "a finite value >= 0");
  }
}

/// Throws unless every component is finite.
inline void finite(std::string_view field, const vec3& v) {
  if (!all_finite(v)) {
    throw config_error(std::string(field), fmt::format("({}, {}, {})", v.x(), v.y(), v.z()), "finite components");
  }
}

}  // namespace validate

PAINTSPH_NAMESPACE_END
