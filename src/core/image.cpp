#include "paintsph/core/image.hpp"

#include <algorithm>
#include <cmath>

PAINTSPH_NAMESPACE_BEGIN

rgba8 colormap(double t) noexcept {
  // Viridis sampled at 5 stops, linearly interpolated.
  static constexpr std::array<std::array<double, 3>, 5> stops{{{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}}};
  if (!(t >= 0.0)) t = 0.0;  // also catches NaN
  t = std::min(t, 1.0);
  const double s = t * 4.0;
  const auto k = std::min<std::size_t>(static_cast<std::size_t>(s), 3);
  const double f = s - static_cast<double>(k);
  auto mix = [&](std::size_t c) { return static_cast<std::uint8_t>(std::lround(stops[k][c] * (1.0 - f) + stops[k + 1][c] * f)); };
  return {mix(0), mix(1), mix(2), 255};
}

PAINTSPH_NAMESPACE_END
