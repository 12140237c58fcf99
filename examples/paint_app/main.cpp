// paint_app: an interactive painting window over paint_session (GLFW + OpenGL, a Dear ImGui panel).
//
// The canvas, seen from above, fills the left of the window; the panel is on the right. Left mouse button: paint
// (a nozzle under the cursor); right button: drag the paint. Keys: 1 ink, 2 watercolor, 3 acrylic, p next pigment,
// + / - brush size, z undo, c clear, s save the painting (PNG), v show the particles, space pause, Esc quit.
//
//   paint_app [--script FILE] [--frames N] [--screenshot PNG] [--out DIR] [--scale S] [--budget SECONDS]
//             [--threads N]
//
// Every frame simulates 1/60 s. Interactively the simulation gets at most --budget seconds of wall time per frame
// (default 0.025; the painting then runs slower than real time instead of freezing the window); a scripted run
// (--script) simulates every frame in full, so its result does not depend on the machine.
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <oneapi/tbb/global_control.h>

#include <paintsph/core/error.hpp>
#include <paintsph/io/png.hpp>

#include "paint_session.hpp"
#include "script.hpp"

#if PAINT_APP_IMGUI
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl2.h>
#include <imgui.h>
#endif

namespace {

namespace ps = paintsph;
using paint_app::paint_kind;
using paint_app::paint_session;

constexpr int panel_width = 280;  // window pixels right of the canvas

struct options {
  std::filesystem::path script, screenshot, out = ".";
  long frames = 0;  // 0 = until the window closes
  int scale = 4;
  double budget = 0.025;
  bool budget_given = false;
  int threads = 0;
};

[[noreturn]] void usage(const std::string& error) {
  fmt::print(stderr,
             "{}usage: paint_app [--script FILE] [--frames N] [--screenshot PNG] [--out DIR] [--scale S] [--budget SECONDS] "
             "[--threads N]\n",
             error.empty() ? "" : fmt::format("paint_app: {}\n", error));
  std::exit(error.empty() ? 0 : 2);
}

double number(std::string_view flag, const std::string& v, double lo, double hi, bool whole = false) {
  std::size_t used = 0;
  double x = 0;
  try {
    x = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || !(x >= lo && x <= hi) || (whole && x != std::floor(x)))
    usage(fmt::format("{} needs a {} in [{}, {}], got '{}'", flag, whole ? "whole number" : "number", lo, hi, v));
  return x;
}

options parse(int argc, char** argv) {
  options o;
  for (int a = 1; a < argc; ++a) {
    const std::string_view f = argv[a];
    if (f == "--help" || f == "-h") usage("");
    if (a + 1 >= argc) usage(fmt::format("{} needs a value (or is unknown)", f));
    const std::string v = argv[++a];
    if (f == "--script") {
      o.script = v;
    } else if (f == "--screenshot") {
      o.screenshot = v;
    } else if (f == "--out") {
      o.out = v;
    } else if (f == "--frames") {
      o.frames = static_cast<long>(number(f, v, 1, 1e7, true));
    } else if (f == "--scale") {
      o.scale = static_cast<int>(number(f, v, 1, 8, true));
    } else if (f == "--budget") {
      o.budget = number(f, v, 0, 1);
      o.budget_given = true;
    } else if (f == "--threads") {
      o.threads = static_cast<int>(number(f, v, 1, 1024, true));
    } else {
      usage(fmt::format("unknown option '{}'", f));
    }
  }
  if (!o.script.empty() && !o.budget_given) o.budget = 0;  // scripted runs are reproducible
  return o;
}

// The app: the session plus what the window shows and the input state.
struct app {
  paint_session session;
  options opt;
  GLFWwindow* window = nullptr;
  int canvas_w = 0, canvas_h = 0;  // canvas area, window pixels
  bool show_particles = false, paused = false, scripted = false;
  int saved = 0;
  int button_down = -1;
  paint_app::frame_report last;
  double frame_ms = 0, render_ms = 0;
  std::string status;

  explicit app(const options& o) : opt(o) {}

  [[nodiscard]] bool on_canvas(double x, double y) const { return x >= 0 && y >= 0 && x < canvas_w && y < canvas_h; }

  void on_button(int button, bool press, double x, double y) {
    if (!press) {
      if (button == button_down) {
        session.release();
        button_down = -1;
      }
      return;
    }
    if (!on_canvas(x, y) || button_down >= 0) return;
    const double u = x / canvas_w, v = y / canvas_h;
    if (button == GLFW_MOUSE_BUTTON_LEFT) {
      session.press_paint(u, v);
      button_down = button;
    } else if (button == GLFW_MOUSE_BUTTON_RIGHT) {
      session.press_drag(u, v);
      button_down = button;
    }
  }

  void on_cursor(double x, double y) {
    if (button_down >= 0) session.move(std::clamp(x / canvas_w, 0.0, 1.0), std::clamp(y / canvas_h, 0.0, 1.0));
  }

  void save_painting() {
    std::filesystem::create_directories(opt.out);
    const auto path = opt.out / fmt::format("painting_{:03d}.png", ++saved);
    ps::io::write_png(path, session.render());
    status = fmt::format("saved {}", path.string());
    fmt::print("paint_app: {}\n", status);
  }

  void set_paint(paint_kind k) {
    button_down = -1;
    session.set_paint(k);
  }

  void on_key(int key) {
    switch (key) {
      case GLFW_KEY_1:
        set_paint(paint_kind::ink);
        break;
      case GLFW_KEY_2:
        set_paint(paint_kind::watercolor);
        break;
      case GLFW_KEY_3:
        set_paint(paint_kind::acrylic);
        break;
      case GLFW_KEY_P:
        session.set_pigment((session.pigment() + 1) % paint_app::pigment_names().size());
        break;
      case GLFW_KEY_EQUAL:
      case GLFW_KEY_KP_ADD:
        session.set_brush_radius(session.brush_radius() * 1.25);
        break;
      case GLFW_KEY_MINUS:
      case GLFW_KEY_KP_SUBTRACT:
        session.set_brush_radius(session.brush_radius() / 1.25);
        break;
      case GLFW_KEY_Z:
        button_down = -1;
        status = session.undo() ? "undone" : "nothing to undo";
        break;
      case GLFW_KEY_C:
        button_down = -1;
        session.clear();
        break;
      case GLFW_KEY_S:
        save_painting();
        break;
      case GLFW_KEY_V:
        show_particles = !show_particles;
        break;
      case GLFW_KEY_SPACE:
        paused = !paused;
        break;
      case GLFW_KEY_ESCAPE:
        glfwSetWindowShouldClose(window, GLFW_TRUE);
        break;
      default:
        break;
    }
  }

  // A scripted event, through the same handlers as the mouse and keyboard.
  void apply(const paint_app::script_event& e) {
    using kind = paint_app::script_event::kind;
    const double x = e.u * canvas_w, y = e.v * canvas_h;
    switch (e.what) {
      case kind::press:
        on_cursor(x, y);
        on_button(e.button == 0 ? GLFW_MOUSE_BUTTON_LEFT : GLFW_MOUSE_BUTTON_RIGHT, true, std::min(x, canvas_w - 0.5),
                  std::min(y, canvas_h - 0.5));
        break;
      case kind::move:
        on_cursor(x, y);
        break;
      case kind::release:
        if (button_down >= 0) on_button(button_down, false, x, y);
        break;
      case kind::key: {
        const char c = e.text[0];
        const int key = c >= 'a' && c <= 'z'   ? GLFW_KEY_A + (c - 'a')
                        : c >= '0' && c <= '9' ? GLFW_KEY_0 + (c - '0')
                        : c == '+'             ? GLFW_KEY_EQUAL
                        : c == '-'             ? GLFW_KEY_MINUS
                        : c == ' '             ? GLFW_KEY_SPACE
                                               : GLFW_KEY_UNKNOWN;
        on_key(key);
        break;
      }
      case kind::paint:
        set_paint(*paint_app::parse_paint(e.text));
        break;
      case kind::pigment:
        session.set_pigment(*paint_app::parse_pigment(e.text));
        break;
      case kind::brush:
        session.set_brush_radius(e.value * 1e-3);
        break;
      case kind::screenshot:
        break;  // taken after the frame is drawn
    }
  }
};

app* the_app(GLFWwindow* w) { return static_cast<app*>(glfwGetWindowUserPointer(w)); }

bool mouse_taken() {
#if PAINT_APP_IMGUI
  return ImGui::GetIO().WantCaptureMouse;
#else
  return false;
#endif
}

void mouse_button_cb(GLFWwindow* w, int button, int action, int /*mods*/) {
  app& a = *the_app(w);
  if (a.scripted) return;
  double x = 0, y = 0;
  glfwGetCursorPos(w, &x, &y);
  if (action == GLFW_PRESS && mouse_taken()) return;
  a.on_button(button, action == GLFW_PRESS, x, y);
}

void cursor_cb(GLFWwindow* w, double x, double y) {
  app& a = *the_app(w);
  if (!a.scripted) a.on_cursor(x, y);
}

void key_cb(GLFWwindow* w, int key, int /*scancode*/, int action, int /*mods*/) {
  app& a = *the_app(w);
#if PAINT_APP_IMGUI
  if (ImGui::GetIO().WantCaptureKeyboard) return;
#endif
  if (!a.scripted && (action == GLFW_PRESS || action == GLFW_REPEAT)) a.on_key(key);
}

void error_cb(int code, const char* text) { fmt::print(stderr, "paint_app: GLFW error {:#x}: {}\n", code, text); }

// Reads the window's framebuffer back (glReadPixels, what the window shows) and writes it as a PNG.
void screenshot(const std::filesystem::path& path, int w, int h) {
  std::vector<unsigned char> px(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
  ps::image img(static_cast<std::size_t>(w), static_cast<std::size_t>(h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const unsigned char* p = &px[(static_cast<std::size_t>(h - 1 - y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)) * 4];
      img.at(static_cast<std::size_t>(x), static_cast<std::size_t>(y)) = ps::rgba8{p[0], p[1], p[2], 255};
    }
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  ps::io::write_png(path, img);
  fmt::print("paint_app: screenshot {} ({} x {})\n", path.string(), w, h);
}

void draw_canvas(GLuint texture, const ps::image& img, int canvas_w, int canvas_h, int fb_w, int fb_h) {
  glViewport(0, 0, fb_w, fb_h);
  glClearColor(0.18f, 0.18f, 0.2f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glBindTexture(GL_TEXTURE_2D, texture);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, static_cast<GLsizei>(img.width()), static_cast<GLsizei>(img.height()), 0, GL_RGBA,
               GL_UNSIGNED_BYTE, img.pixels().data());
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glOrtho(0, fb_w, fb_h, 0, -1, 1);  // window pixels, y down
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glEnable(GL_TEXTURE_2D);
  glColor4f(1, 1, 1, 1);
  glBegin(GL_QUADS);
  glTexCoord2f(0, 0);
  glVertex2i(0, 0);
  glTexCoord2f(1, 0);
  glVertex2i(canvas_w, 0);
  glTexCoord2f(1, 1);
  glVertex2i(canvas_w, canvas_h);
  glTexCoord2f(0, 1);
  glVertex2i(0, canvas_h);
  glEnd();
  glDisable(GL_TEXTURE_2D);
}

#if PAINT_APP_IMGUI
void draw_panel(app& a, int fb_h) {
  ImGui::SetNextWindowPos(ImVec2(static_cast<float>(a.canvas_w), 0));
  ImGui::SetNextWindowSize(ImVec2(static_cast<float>(panel_width), static_cast<float>(fb_h)));
  ImGui::Begin("paintsph", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  ImGui::TextUnformatted("Paint (keys 1 2 3)");
  int paint = static_cast<int>(a.session.paint());
  const int before = paint;
  ImGui::RadioButton("ink (Clavet)", &paint, 0);
  ImGui::RadioButton("watercolor (PCISPH)", &paint, 1);
  ImGui::RadioButton("acrylic (viscoelastic)", &paint, 2);
  if (paint != before) a.set_paint(static_cast<paint_kind>(paint));
  ImGui::Separator();
  ImGui::TextUnformatted("Pigment (key p)");
  const auto names = paint_app::pigment_names();
  for (std::size_t k = 0; k < names.size(); ++k)
    if (ImGui::RadioButton(std::string(names[k]).c_str(), a.session.pigment() == k)) a.session.set_pigment(k);
  float radius_mm = static_cast<float>(a.session.brush_radius() * 1e3);
  if (ImGui::SliderFloat("brush, mm", &radius_mm, 1.5f, 20.0f, "%.1f")) a.session.set_brush_radius(static_cast<double>(radius_mm) * 1e-3);
  ImGui::Checkbox("show particles (v)", &a.show_particles);
  ImGui::Checkbox("pause (space)", &a.paused);
  ImGui::Separator();
  if (ImGui::Button("Undo (z)")) a.on_key(GLFW_KEY_Z);
  ImGui::SameLine();
  if (ImGui::Button("Clear (c)")) a.on_key(GLFW_KEY_C);
  ImGui::SameLine();
  if (ImGui::Button("Save PNG (s)")) a.save_painting();
  ImGui::Separator();
  ImGui::Text("frame %.1f ms (%.0f fps)", a.frame_ms, a.frame_ms > 0 ? 1000.0 / a.frame_ms : 0.0);
  ImGui::Text("simulation %.1f ms, render %.1f ms", a.last.seconds * 1e3, a.render_ms);
  ImGui::Text("particles %zu", a.session.particle_count());
  ImGui::Text("sub-steps %zu%s", a.last.step.substeps, a.last.step.frame_incomplete ? " (budget hit)" : "");
  ImGui::Text("simulated %.2f s, undo %zu", a.session.time(), a.session.undo_levels());
  if (!a.status.empty()) ImGui::TextWrapped("%s", a.status.c_str());
  ImGui::End();
}
#endif

}  // namespace

int main(int argc, char** argv) try {
  const options opt = parse(argc, argv);
  std::unique_ptr<tbb::global_control> threads;
  if (opt.threads > 0)
    threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(opt.threads));
  std::vector<paint_app::script_event> script;
  if (!opt.script.empty()) script = paint_app::read_script(opt.script);

  app a(opt);
  a.scripted = !opt.script.empty();
  a.canvas_w = static_cast<int>(a.session.width()) * opt.scale;
  a.canvas_h = static_cast<int>(a.session.height()) * opt.scale;

  glfwSetErrorCallback(error_cb);
  if (!glfwInit()) {
    fmt::print(stderr, "paint_app: cannot initialise GLFW (no display? under X11 set DISPLAY, or run it under xvfb-run)\n");
    return 3;
  }
  glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);
  a.window = glfwCreateWindow(a.canvas_w + panel_width, a.canvas_h, "paintsph paint app", nullptr, nullptr);
  if (a.window == nullptr) {
    fmt::print(stderr, "paint_app: cannot open a {} x {} OpenGL window\n", a.canvas_w + panel_width, a.canvas_h);
    glfwTerminate();
    return 3;
  }
  glfwMakeContextCurrent(a.window);
  glfwSwapInterval(a.scripted ? 0 : 1);
  glfwSetWindowUserPointer(a.window, &a);
  glfwSetMouseButtonCallback(a.window, mouse_button_cb);
  glfwSetCursorPosCallback(a.window, cursor_cb);
  glfwSetKeyCallback(a.window, key_cb);
#if PAINT_APP_IMGUI
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(a.window, true);  // chains to the callbacks above
  ImGui_ImplOpenGL2_Init();
#endif
  GLuint texture = 0;
  glGenTextures(1, &texture);
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP);
  fmt::print("paint_app: {} x {} canvas pixels ({:.0f} x {:.0f} mm), {}\n", a.session.width(), a.session.height(),
             a.session.settings().canvas_width * 1e3, a.session.settings().canvas_height * 1e3,
             a.scripted ? fmt::format("script {}", opt.script.string()) : std::string("left button paints, right button drags"));

  const ps::advance_limits limits{.max_substeps = 0, .max_seconds = opt.budget};
  std::size_t next_event = 0;
  auto last_frame = std::chrono::steady_clock::now();
  double ms_sum = 0, sim_sum = 0;
  for (long frame = 0; !glfwWindowShouldClose(a.window); ++frame) {
    glfwPollEvents();
    std::vector<std::filesystem::path> shots;
    while (next_event < script.size() && script[next_event].frame <= frame) {
      const auto& e = script[next_event++];
      a.apply(e);
      if (e.what == paint_app::script_event::kind::screenshot) shots.push_back(e.text);
    }
    if (!a.paused) a.last = a.session.step(1.0 / 60, limits);
    const auto r0 = std::chrono::steady_clock::now();
    const ps::image& img = a.session.render(a.show_particles);
    a.render_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - r0).count();
    int fb_w = 0, fb_h = 0;
    glfwGetFramebufferSize(a.window, &fb_w, &fb_h);
    draw_canvas(texture, img, a.canvas_w, a.canvas_h, fb_w, fb_h);
#if PAINT_APP_IMGUI
    ImGui_ImplOpenGL2_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    draw_panel(a, fb_h);
    ImGui::Render();
    ImGui_ImplOpenGL2_RenderDrawData(ImGui::GetDrawData());
#else
    if (frame % 15 == 0)
      glfwSetWindowTitle(a.window, fmt::format("paintsph: {} / {} / {:.1f} mm  |  {:.1f} ms  {} particles",
                                               paint_app::name(a.session.paint()), paint_app::pigment_names()[a.session.pigment()],
                                               a.session.brush_radius() * 1e3, a.frame_ms, a.session.particle_count())
                                       .c_str());
#endif
    const bool last = opt.frames > 0 && frame + 1 >= opt.frames;
    if (last && !opt.screenshot.empty()) shots.push_back(opt.screenshot);
    for (const auto& p : shots) screenshot(p, fb_w, fb_h);
    glfwSwapBuffers(a.window);
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - last_frame).count();
    last_frame = now;
    a.frame_ms = frame == 0 ? ms : 0.9 * a.frame_ms + 0.1 * ms;
    ms_sum += ms;
    sim_sum += a.last.seconds;
    if (a.scripted && (frame + 1) % 30 == 0)
      fmt::print("  frame {:4d}  {:10s} {:6} particles  {:6.1f} ms/frame (simulation {:6.1f} ms)\n", frame + 1,
                 paint_app::name(a.session.paint()), a.session.particle_count(), ms_sum / static_cast<double>(frame + 1),
                 1e3 * sim_sum / static_cast<double>(frame + 1));
    if (last) break;
  }
  glDeleteTextures(1, &texture);
#if PAINT_APP_IMGUI
  ImGui_ImplOpenGL2_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
#endif
  glfwDestroyWindow(a.window);
  glfwTerminate();
  return 0;
} catch (const ps::config_error& e) {
  fmt::print(stderr, "paint_app: {}\n", e.what());
  return 2;
} catch (const std::exception& e) {
  fmt::print(stderr, "paint_app: {}\n", e.what());
  return 1;
}
