#include "paintsph/render/kubelka_munk.hpp"

#include <algorithm>
#include <cmath>

#include "paintsph/core/parallel.hpp"

#include "paintsph/core/error.hpp"
#include "paintsph/core/validate.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace render {

namespace {
// One channel in double; see the header for the formulas. Written with e = exp(-bSx) so thick layers
// neither overflow sinh/cosh nor divide by zero.
void layer_channel(double K, double S, double x, double& R, double& T) {
  if (!(x > 0.0) || (K <= 0.0 && S <= 0.0)) {
    R = 0.0;
    T = 1.0;
    return;
  }
  if (S <= 0.0) {  // pure absorber
    R = 0.0;
    T = std::exp(-K * x);
    return;
  }
  const double a = 1.0 + K / S;
  const double b = std::sqrt(std::max(a * a - 1.0, 0.0));
  const double y = b * S * x;
  if (y < 1e-4) {
    // Series in y (covers K = 0, where b = 0): sinh y / b = Sx (1 + y^2/6), cosh y = 1 + y^2/2.
    const double sx = S * x * (1.0 + y * y / 6.0), ch = 1.0 + 0.5 * y * y;
    const double c = a * sx + ch;
    R = sx / c;
    T = 1.0 / c;
    return;
  }
  const double e = std::exp(-y), e2 = e * e;
  const double c = a * (1.0 - e2) + b * (1.0 + e2);
  R = (1.0 - e2) / c;
  T = 2.0 * b * e / c;
}

double srgb_encode(double v) {
  v = std::clamp(v, 0.0, 1.0);
  return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
}

std::uint8_t to_byte(double v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); }

km_pigment curtis(std::string name, rgb K, rgb S) { return {std::move(name), K, S, "Curtis et al. 1997, Fig. 5"}; }

rgb v3(double r, double g, double b) { return {static_cast<real>(r), static_cast<real>(g), static_cast<real>(b)}; }

std::vector<km_pigment> make_presets() {
  std::vector<km_pigment> p;
  // Derived from appearance: (unit layer over white, over black), linear RGB; approximate swatch colours.
  p.push_back(km_from_appearance("ultramarine", v3(0.05, 0.15, 0.60), v3(0.005, 0.014, 0.06)));
  p.push_back(km_from_appearance("cadmium yellow", v3(0.85, 0.76, 0.04), v3(0.50, 0.44, 0.02)));
  p.push_back(km_from_appearance("alizarin crimson", v3(0.55, 0.03, 0.08), v3(0.02, 0.005, 0.01)));
  p.push_back(km_from_appearance("burnt sienna", v3(0.45, 0.15, 0.06), v3(0.06, 0.03, 0.015)));
  p.push_back(km_from_appearance("ivory black", v3(0.04, 0.04, 0.045), v3(0.02, 0.02, 0.022)));
  p.push_back(km_from_appearance("titanium white", v3(0.94, 0.94, 0.93), v3(0.80, 0.80, 0.79)));
  p.push_back(km_from_appearance("phthalo blue", v3(0.03, 0.18, 0.55), v3(0.005, 0.02, 0.05)));
  // Curtis et al. 1997, Figure 5 (published K, S).
  p.push_back(curtis("quinacridone rose", v3(0.22, 1.47, 0.57), v3(0.05, 0.003, 0.03)));
  p.push_back(curtis("indian red", v3(0.46, 1.07, 1.50), v3(1.28, 0.38, 0.21)));
  p.push_back(curtis("curtis cadmium yellow", v3(0.10, 0.36, 3.45), v3(0.97, 0.65, 0.007)));
  p.push_back(curtis("hookers green", v3(1.62, 0.61, 1.64), v3(0.01, 0.012, 0.003)));
  p.push_back(curtis("cerulean blue", v3(1.52, 0.32, 0.25), v3(0.06, 0.26, 0.40)));
  p.push_back(curtis("burnt umber", v3(0.74, 1.54, 2.10), v3(0.09, 0.09, 0.004)));
  p.push_back(curtis("cadmium red", v3(0.14, 1.08, 1.68), v3(0.77, 0.015, 0.018)));
  p.push_back(curtis("brilliant orange", v3(0.13, 0.81, 3.45), v3(0.005, 0.009, 0.007)));
  p.push_back(curtis("hansa yellow", v3(0.06, 0.21, 1.78), v3(0.50, 0.88, 0.009)));
  p.push_back(curtis("phthalo green", v3(1.55, 0.47, 0.63), v3(0.01, 0.05, 0.035)));
  p.push_back(curtis("french ultramarine", v3(0.86, 0.86, 0.06), v3(0.005, 0.005, 0.09)));
  p.push_back(curtis("interference lilac", v3(0.08, 0.11, 0.07), v3(1.25, 0.42, 1.43)));
  return p;
}

const std::vector<km_pigment>& presets() {
  static const std::vector<km_pigment> p = make_presets();
  return p;
}
}  // namespace

km_layer km_layer_of(const rgb& K, const rgb& S, real thickness) noexcept {
  km_layer l;
  for (std::size_t c = 0; c < 3; ++c) {
    double R = 0, T = 1;
    layer_channel(static_cast<double>(K[c]), static_cast<double>(S[c]), static_cast<double>(thickness), R, T);
    l.R[c] = static_cast<real>(R);
    l.T[c] = static_cast<real>(T);
  }
  return l;
}

km_layer km_composite(const km_layer& top, const km_layer& bottom) noexcept {
  km_layer l;
  for (std::size_t c = 0; c < 3; ++c) {
    const double r1 = static_cast<double>(top.R[c]), t1 = static_cast<double>(top.T[c]);
    const double r2 = static_cast<double>(bottom.R[c]), t2 = static_cast<double>(bottom.T[c]);
    const double d = 1.0 - r1 * r2;  // > 0 while both reflectances are below 1
    const double inv = d > 1e-12 ? 1.0 / d : 1e12;
    l.R[c] = static_cast<real>(r1 + t1 * t1 * r2 * inv);
    l.T[c] = static_cast<real>(t1 * t2 * inv);
  }
  return l;
}

void km_mix(std::span<const km_pigment> pigments, std::span<const real> weights, rgb& K, rgb& S) {
  if (weights.size() != pigments.size())
    throw config_error("km_mix weights.size()", fmt::format("{}", weights.size()), fmt::format("pigments.size() = {}", pigments.size()));
  K = {0, 0, 0};
  S = {0, 0, 0};
  for (std::size_t k = 0; k < pigments.size(); ++k)
    for (std::size_t c = 0; c < 3; ++c) {
      K[c] += weights[k] * pigments[k].K[c];
      S[c] += weights[k] * pigments[k].S[c];
    }
}

km_pigment km_from_appearance(std::string name, const rgb& over_white, const rgb& over_black) {
  km_pigment p;
  p.source = "derived from appearance (km_from_appearance)";
  for (std::size_t c = 0; c < 3; ++c) {
    const double w = static_cast<double>(over_white[c]), bl = static_cast<double>(over_black[c]);
    if (!(bl > 0.0 && bl < w && w < 1.0))
      throw config_error(fmt::format("km_from_appearance({}) channel {}", name, c), fmt::format("over_white = {}, over_black = {}", w, bl),
                         "0 < over_black < over_white < 1");
    // Curtis et al. 1997, section 5.1.
    const double a = 0.5 * (w + (bl - w + 1.0) / bl);
    const double b = std::sqrt(a * a - 1.0);
    const double z = (b * b - (a - w) * (a - 1.0)) / (b * (1.0 - w));
    const double s = 0.5 * std::log((z + 1.0) / (z - 1.0)) / b;  // arccoth(z) / b
    p.S[c] = static_cast<real>(s);
    p.K[c] = static_cast<real>(s * (a - 1.0));
  }
  p.name = std::move(name);
  return p;
}

namespace pigments {
std::span<const km_pigment> all() { return presets(); }
const km_pigment& by_name(std::string_view name) {
  for (const auto& p : presets())
    if (p.name == name) return p;
  std::string names;
  for (const auto& p : presets()) names += (names.empty() ? "" : ", ") + p.name;
  throw config_error("pigments::by_name", std::string(name), fmt::format("one of: {}", names));
}
const km_pigment& ultramarine() { return by_name("ultramarine"); }
const km_pigment& cadmium_yellow() { return by_name("cadmium yellow"); }
const km_pigment& alizarin_crimson() { return by_name("alizarin crimson"); }
const km_pigment& burnt_sienna() { return by_name("burnt sienna"); }
const km_pigment& ivory_black() { return by_name("ivory black"); }
const km_pigment& titanium_white() { return by_name("titanium white"); }
const km_pigment& phthalo_blue() { return by_name("phthalo blue"); }
const km_pigment& quinacridone_rose() { return by_name("quinacridone rose"); }
const km_pigment& phthalo_green() { return by_name("phthalo green"); }
const km_pigment& french_ultramarine() { return by_name("french ultramarine"); }
const km_pigment& hansa_yellow() { return by_name("hansa yellow"); }
const km_pigment& cerulean_blue() { return by_name("cerulean blue"); }
const km_pigment& curtis_cadmium_yellow() { return by_name("curtis cadmium yellow"); }
}  // namespace pigments

void km_settings::validate() const {
  if (pigments.empty()) throw config_error("km_settings.pigments.size()", "0", "at least 1 pigment (one per map component)");
  for (std::size_t k = 0; k < pigments.size(); ++k)
    for (std::size_t c = 0; c < 3; ++c) {
      validate::non_negative(fmt::format("km_settings.pigments[{}].K[{}]", k, c), pigments[k].K[c]);
      validate::non_negative(fmt::format("km_settings.pigments[{}].S[{}]", k, c), pigments[k].S[c]);
    }
  for (std::size_t c = 0; c < 3; ++c) validate::in_range(fmt::format("km_settings.paper[{}]", c), paper[c], real(0), real(1));
  validate::non_negative("km_settings.thickness_scale", thickness_scale);
}

std::vector<real> kubelka_munk_reflectance(const km_input& in, const km_settings& settings) {
  settings.validate();
  if (in.width == 0 || in.height == 0)
    throw config_error("km_input.width x height", fmt::format("{} x {}", in.width, in.height), "at least 1 x 1 pixels");
  const std::size_t K = settings.pigments.size(), n = in.width * in.height;
  for (std::size_t l = 0; l < in.layers.size(); ++l)
    if (in.layers[l].size() != n * K)
      throw config_error(fmt::format("km_input.layers[{}].size()", l), fmt::format("{}", in.layers[l].size()),
                         fmt::format("width * height * pigments = {} * {} * {} = {}", in.width, in.height, K, n * K));
  const std::size_t pm = in.paper_map.size();
  if (pm != 0 && pm != n && pm != 3 * n)
    throw config_error("km_input.paper_map.size()", fmt::format("{}", pm),
                       fmt::format("0, width * height = {} or 3 * width * height = {}", n, 3 * n));
  // A NaN or infinite amount would render as a black pixel without a word: reject it.
  for (std::size_t l = 0; l < in.layers.size(); ++l)
    for (std::size_t i = 0; i < in.layers[l].size(); ++i)
      if (!std::isfinite(in.layers[l][i]))
        throw config_error(fmt::format("km_input.layers[{}][{}] (pixel {}, pigment {})", l, i, i / K, i % K),
                           fmt::format("{}", in.layers[l][i]), "a finite amount");
  for (std::size_t i = 0; i < pm; ++i)
    if (!std::isfinite(in.paper_map[i]))
      throw config_error(fmt::format("km_input.paper_map[{}]", i), fmt::format("{}", in.paper_map[i]), "a finite value in [0, 1]");
  std::vector<real> out(3 * n);
  parallel_for_ranges(n, 1024, [&](std::size_t r_begin, std::size_t r_end) {
    for (std::size_t p = r_begin; p != r_end; ++p) {
      km_layer acc;  // the paper: R = paper reflectance, T = 0
      for (std::size_t c = 0; c < 3; ++c) {
        real pr = settings.paper[c];
        if (pm == n) pr *= in.paper_map[p];
        if (pm == 3 * n) pr = in.paper_map[3 * p + c];
        acc.R[c] = std::clamp(pr, real(0), real(1));
        acc.T[c] = 0;
      }
      // Bottom layer first, each composited over what is below it.
      for (std::size_t l = in.layers.size(); l-- > 0;) {
        const real* a = in.layers[l].data() + p * K;
        rgb Kx{0, 0, 0}, Sx{0, 0, 0};
        for (std::size_t k = 0; k < K; ++k) {
          // Negative amounts (splat ringing) and non-finite ones count as no pigment.
          const real amount = std::isfinite(a[k]) && a[k] > real(0) ? a[k] * settings.thickness_scale : real(0);
          for (std::size_t c = 0; c < 3; ++c) {
            Kx[c] += amount * settings.pigments[k].K[c];
            Sx[c] += amount * settings.pigments[k].S[c];
          }
        }
        // K x and S x already hold the thickness: a unit-thickness layer of the summed coefficients.
        acc = km_composite(km_layer_of(Kx, Sx, real(1)), acc);
      }
      for (std::size_t c = 0; c < 3; ++c) out[3 * p + c] = acc.R[c];
    }
  });
  return out;
}

image to_image(std::span<const real> px, std::size_t width, std::size_t height, bool srgb) {
  if (px.size() != width * height * 3)
    throw config_error("to_image rgb_pixels.size()", fmt::format("{}", px.size()),
                       fmt::format("3 * width * height = {}", 3 * width * height));
  // The first non-finite value in pixel order is reported (checked before the parallel encoding, so the message
  // does not depend on the thread count).
  for (std::size_t i = 0; i < px.size(); ++i)
    if (!std::isfinite(px[i]))
      throw config_error(fmt::format("to_image rgb_pixels[{}] (pixel ({}, {}))", i, (i / 3) % width, (i / 3) / width),
                         fmt::format("{}", static_cast<double>(px[i])), "a finite reflectance (values are clamped to [0, 1])");
  image img(width, height);
  parallel_for_ranges(height, 8, [&](std::size_t y0, std::size_t y1) {
    for (std::size_t y = y0; y < y1; ++y)
      for (std::size_t x = 0; x < width; ++x) {
        const std::size_t p = y * width + x;
        double v[3];
        for (std::size_t c = 0; c < 3; ++c) {
          const double lin = static_cast<double>(px[3 * p + c]);
          v[c] = srgb ? srgb_encode(lin) : lin;
        }
        img.at(x, y) = {to_byte(v[0]), to_byte(v[1]), to_byte(v[2]), 255};
      }
  });
  return img;
}

image kubelka_munk(const km_input& in, const km_settings& settings) {
  return to_image(kubelka_munk_reflectance(in, settings), in.width, in.height, settings.srgb);
}

}  // namespace render

PAINTSPH_NAMESPACE_END
