// Reader of the paint app's scripted input (script.hpp).
#include "script.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "paint_session.hpp"

namespace paint_app {

namespace {
double number(std::istringstream& in, const std::string& where, const char* what) {
  std::string word;
  if (!(in >> word)) throw std::runtime_error(fmt::format("{}: missing {}", where, what));
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(word, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != word.size() || !std::isfinite(v))
    throw std::runtime_error(fmt::format("{}: {} must be a number, got '{}'", where, what, word));
  return v;
}

double fraction(std::istringstream& in, const std::string& where, const char* what) {
  const double v = number(in, where, what);
  if (v < 0 || v > 1) throw std::runtime_error(fmt::format("{}: {} must be a canvas fraction in [0, 1], got {}", where, what, v));
  return v;
}
}  // namespace

std::vector<script_event> read_script(const std::filesystem::path& path) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error(fmt::format("cannot read the script {}", path.string()));
  std::vector<script_event> out;
  std::string line;
  for (int n = 1; std::getline(file, line); ++n) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream in(line);
    std::string frame_word;
    if (!(in >> frame_word)) continue;
    const std::string where = fmt::format("{}:{}", path.string(), n);
    script_event e;
    std::size_t used = 0;
    try {
      e.frame = std::stoi(frame_word, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != frame_word.size() || e.frame < 0)
      throw std::runtime_error(fmt::format("{}: the line must start with a frame number >= 0, got '{}'", where, frame_word));
    if (!out.empty() && e.frame < out.back().frame)
      throw std::runtime_error(
          fmt::format("{}: frame {} comes after frame {}; events must be in frame order", where, e.frame, out.back().frame));
    std::string verb;
    if (!(in >> verb)) throw std::runtime_error(fmt::format("{}: missing the event after the frame number", where));
    if (verb == "press") {
      e.what = script_event::kind::press;
      std::string b;
      in >> b;
      if (b != "left" && b != "right") throw std::runtime_error(fmt::format("{}: press needs 'left' or 'right', got '{}'", where, b));
      e.button = b == "left" ? 0 : 1;
      e.u = fraction(in, where, "U");
      e.v = fraction(in, where, "V");
    } else if (verb == "move") {
      e.what = script_event::kind::move;
      e.u = fraction(in, where, "U");
      e.v = fraction(in, where, "V");
    } else if (verb == "release") {
      e.what = script_event::kind::release;
    } else if (verb == "key") {
      e.what = script_event::kind::key;
      if (!(in >> e.text) || e.text.size() != 1)
        throw std::runtime_error(fmt::format("{}: key needs one character, got '{}'", where, e.text));
    } else if (verb == "paint") {
      e.what = script_event::kind::paint;
      in >> e.text;
      if (!parse_paint(e.text)) throw std::runtime_error(fmt::format("{}: unknown paint '{}' (ink, watercolor or acrylic)", where, e.text));
    } else if (verb == "pigment") {
      e.what = script_event::kind::pigment;
      in >> e.text;
      std::replace(e.text.begin(), e.text.end(), '_', ' ');
      if (!parse_pigment(e.text)) {
        std::string names;
        for (const auto p : pigment_names()) names += fmt::format("{}'{}'", names.empty() ? "" : ", ", p);
        throw std::runtime_error(fmt::format("{}: unknown pigment '{}' (one of {}, spaces as '_')", where, e.text, names));
      }
    } else if (verb == "brush") {
      e.what = script_event::kind::brush;
      e.value = number(in, where, "the radius in mm");
      if (!(e.value > 0)) throw std::runtime_error(fmt::format("{}: the brush radius must be > 0 mm, got {}", where, e.value));
    } else if (verb == "screenshot") {
      e.what = script_event::kind::screenshot;
      if (!(in >> e.text)) throw std::runtime_error(fmt::format("{}: screenshot needs a path", where));
    } else {
      throw std::runtime_error(
          fmt::format("{}: unknown event '{}' (press, move, release, key, paint, pigment, brush or screenshot)", where, verb));
    }
    std::string extra;
    if (in >> extra) throw std::runtime_error(fmt::format("{}: unexpected '{}' at the end of the line", where, extra));
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace paint_app
