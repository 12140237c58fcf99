// check_screenshot: checks the paint app's screenshot against an expectation file (test_strokes.expect): along
// each segment of canvas fractions the pixels must be of a colour class (blue, red, yellow, black or paper).
//
//   check_screenshot SHOT.png EXPECT_FILE [--scale S]
//
// The canvas is the top-left session width x height pixels times --scale (4, the app's default) of the screenshot;
// the paper colour is the session's (paint_session::paper_colour()). A stroke segment passes when at least 90% of
// its 25 samples are of the class (its ends may be soft); a paper segment when all are paper (each channel within 6).
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <fmt/format.h>

#include <paintsph/io/png.hpp>

#include "paint_session.hpp"

namespace {
bool of_class(const std::string& c, const paintsph::rgba8& p, const paintsph::rgba8& paper) {
  const int r = p.r, g = p.g, b = p.b;
  if (c == "paper") return std::abs(r - paper.r) <= 6 && std::abs(g - paper.g) <= 6 && std::abs(b - paper.b) <= 6;
  if (c == "blue") return b > r + 30 && b > g + 15;
  if (c == "red") return r > g + 40 && r > b + 20;
  if (c == "yellow") return r > b + 40 && g > b + 40;
  if (c == "black") return r < 110 && g < 110 && b < 110;
  return false;
}
}  // namespace

int main(int argc, char** argv) try {
  if (argc != 3 && !(argc == 5 && std::string(argv[3]) == "--scale")) {
    fmt::print(stderr, "usage: check_screenshot SHOT.png EXPECT_FILE [--scale S]\n");
    return 2;
  }
  const int scale = argc == 5 ? std::atoi(argv[4]) : 4;
  if (scale < 1 || scale > 8) {
    fmt::print(stderr, "check_screenshot: --scale needs a whole number in [1, 8], got '{}'\n", argv[4]);
    return 2;
  }
  const paintsph::image shot = paintsph::io::read_png(argv[1]);
  const paint_app::paint_session session;
  const paintsph::rgba8 paper = session.paper_colour();
  const double cw = static_cast<double>(session.width() * static_cast<std::size_t>(scale));
  const double ch = static_cast<double>(session.height() * static_cast<std::size_t>(scale));
  if (shot.width() < static_cast<std::size_t>(cw) || shot.height() < static_cast<std::size_t>(ch)) {
    fmt::print(stderr, "check_screenshot: {} is {} x {} pixels, smaller than the {} x {} canvas\n", argv[1], shot.width(), shot.height(),
               cw, ch);
    return 1;
  }
  std::ifstream in(argv[2]);
  if (!in) {
    fmt::print(stderr, "check_screenshot: cannot read {}\n", argv[2]);
    return 2;
  }
  int failures = 0, segments = 0;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (const auto h = line.find('#'); h != std::string::npos) line.erase(h);
    std::istringstream ls(line);
    std::string cls;
    double u0 = 0, v0 = 0, u1 = 0, v1 = 0;
    if (!(ls >> cls)) continue;
    if (!(ls >> u0 >> v0 >> u1 >> v1) || (cls != "paper" && cls != "blue" && cls != "red" && cls != "yellow" && cls != "black")) {
      fmt::print(stderr, "check_screenshot: {}:{}: expected 'CLASS U0 V0 U1 V1' with CLASS paper, blue, red, yellow or black\n", argv[2],
                 n);
      return 2;
    }
    constexpr int samples = 25;
    int hits = 0;
    std::string misses;
    for (int k = 0; k < samples; ++k) {
      const double t = k / double(samples - 1);
      const auto x = static_cast<std::size_t>((u0 + t * (u1 - u0)) * (cw - 1));
      const auto y = static_cast<std::size_t>((v0 + t * (v1 - v0)) * (ch - 1));
      const paintsph::rgba8 p = shot.at(x, y);
      if (of_class(cls, p, paper))
        ++hits;
      else if (misses.size() < 200)
        misses += fmt::format(" ({}, {}) = {},{},{}", x, y, p.r, p.g, p.b);
    }
    const bool ok = cls == "paper" ? hits == samples : hits * 10 >= samples * 9;
    ++segments;
    failures += ok ? 0 : 1;
    fmt::print("{} {:6s} ({:.2f}, {:.2f}) - ({:.2f}, {:.2f}): {}/{} samples{}\n", ok ? "ok  " : "FAIL", cls, u0, v0, u1, v1, hits, samples,
               ok ? "" : fmt::format("; not {}:{}", cls, misses));
  }
  fmt::print("check_screenshot: {} of {} segments as expected (paper {},{},{})\n", segments - failures, segments, paper.r, paper.g,
             paper.b);
  return failures == 0 && segments > 0 ? 0 : 1;
} catch (const std::exception& e) {
  fmt::print(stderr, "check_screenshot: {}\n", e.what());
  return 1;
}
