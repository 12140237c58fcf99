#pragma once
/// @file
/// Scripted input for the paint app: a text file of timed events, replayed through the same handlers as the
/// mouse and the keyboard (so a headless run covers the window's input path).
///
/// One event per line, `#` starts a comment, blank lines are ignored:
///
///   FRAME press left|right U V     mouse button down at canvas point (U, V) (fractions in [0, 1], V down)
///   FRAME move U V                 cursor to (U, V)
///   FRAME release                  mouse button up (the one that is down)
///   FRAME key K                    a key press: one character of the app's key bindings (1 2 3 z c p s ...)
///   FRAME paint ink|watercolor|acrylic
///   FRAME pigment NAME             one of paint_app::pigment_names(), spaces written as '_' (cadmium_yellow)
///   FRAME brush MM                 brush radius, mm
///   FRAME screenshot PATH          read the window's framebuffer back and write it as a PNG
///
/// FRAME is the 0-based frame number at whose start the event is applied; events must be in frame order.

#include <filesystem>
#include <string>
#include <vector>

namespace paint_app {

/// One scripted event.
struct script_event {
  /// What happens.
  enum class kind { press, move, release, key, paint, pigment, brush, screenshot };
  int frame = 0;  ///< frame at whose start it is applied (>= 0)
  kind what = kind::move;
  int button = 0;       ///< press: 0 = left (paint), 1 = right (drag)
  double u = 0, v = 0;  ///< press, move: canvas point, fractions in [0, 1]
  double value = 0;     ///< brush: radius, mm (> 0)
  std::string text;     ///< key: the key; paint, pigment: the name (underscores as spaces); screenshot: the path
};

/// Reads a script (see the file comment). Throws std::runtime_error naming the file, the line and what is
/// wrong with it (unknown event, missing or bad value, frames out of order).
[[nodiscard]] std::vector<script_event> read_script(const std::filesystem::path& path);

}  // namespace paint_app
