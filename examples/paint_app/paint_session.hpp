#pragma once
/// @file
/// paint_session: everything the paint app does except the window. It owns the simulation of the paint in
/// use (ink: Clavet double density relaxation; watercolor: PCISPH + Fick diffusion + Lucas-Washburn
/// absorption into paper; acrylic: PCISPH + implicit viscosity + von Mises viscoelasticity), the brush (a
/// nozzle under the cursor), the right-button drag, the undo stack (basic_simulation::save_state() /
/// restore_state() at the start of every stroke) and the render of the painting to RGBA (Kubelka-Munk).
///
/// The canvas lies in the world's y = 0 plane, seen from above: canvas coordinates (u, v) are fractions in
/// [0, 1] of its width (u, world +x, to the right) and height (v, world +z, down the image). Row 0 of the
/// image is v = 0.
///
/// Paints. Each paint is its own simulation (a policy bundle); switching paint "dries" what is on the canvas:
/// the pigment per area of the old simulation (standing liquid and, for watercolor, what the paper took) is
/// added to the dried layer, and a new, empty simulation of the new paint starts on top of it. Every
/// simulation holds one fluid material per pigment of the palette (pigment k at concentration
/// session_settings::concentration, the others 0), so the brush picks the pigment by the material it emits.
///
/// Undo. press_paint() and press_drag() push a checkpoint (the paint, the simulation's saved state and the
/// dried layer) before the stroke changes anything; undo() pops the newest and restores it bitwise (when the
/// stroke was made with another paint than the one now in use, that paint's simulation is rebuilt first and
/// becomes the paint in use again). The stack keeps the last session_settings::undo_depth strokes.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include <paintsph/core/image.hpp>
#include <paintsph/step_report.hpp>

namespace paint_app {

/// The three paints.
enum class paint_kind : std::uint8_t {
  ink = 0,         ///< Clavet ink on a sealed canvas (double density relaxation, viscosity impulses)
  watercolor = 1,  ///< watercolor on absorbent paper (PCISPH, Fick diffusion, Lucas-Washburn absorption)
  acrylic = 2,     ///< thick acrylic on a sealed canvas (PCISPH, implicit viscosity, von Mises viscoelasticity)
};

/// Number of paint kinds.
inline constexpr std::size_t paint_kind_count = 3;

/// "ink", "watercolor" or "acrylic".
[[nodiscard]] std::string_view name(paint_kind k) noexcept;
/// The paint of that name (as name() spells it), or nothing.
[[nodiscard]] std::optional<paint_kind> parse_paint(std::string_view s) noexcept;

/// The palette's pigments, in component order (render::pigments presets): "ultramarine", "alizarin crimson",
/// "cadmium yellow", "ivory black".
[[nodiscard]] std::span<const std::string_view> pigment_names() noexcept;
/// Index of the pigment of that name in pigment_names(), or nothing.
[[nodiscard]] std::optional<std::size_t> parse_pigment(std::string_view s) noexcept;

/// Canvas, brush and render settings (units in each comment).
struct session_settings {
  double canvas_width = 0.24;          ///< canvas extent along u (world x), m, in [0.02, 2]
  double canvas_height = 0.16;         ///< canvas extent along v (world z), m, in [0.02, 2]
  double spacing = 1.5e-3;             ///< particle spacing, m, in [5e-4, 0.01]
  double pixel = 1.0e-3;               ///< edge of one image pixel (one paper map cell), m, in [spacing / 4, spacing * 2]
  double brush_radius = 4e-3;          ///< radius of the brush's nozzle, m, in [spacing, 0.05]
  double flow_speed = 0.1;             ///< exit speed of paint from the brush, m/s, in [0.01, 2]; rate = pi r^2 flow_speed
  double concentration = 0.1;          ///< pigment mass fraction of the paints, in (0, 1]
  double km_thickness = 1.0;           ///< Kubelka-Munk layer thickness of one particle layer's pigment, in (0, 100]
  std::size_t undo_depth = 8;          ///< strokes kept for undo, in [1, 100]
  std::size_t max_particles = 60'000;  ///< most paint particles on the canvas, in [100, 10'000'000]; the brush stops there

  /// Throws paintsph::config_error naming the field, the value and the valid range.
  void validate() const;
};

/// What one step() did.
struct frame_report {
  paintsph::step_report step;  ///< the simulation's report of this frame
  std::size_t emitted = 0;     ///< particles the brush added this frame
  double seconds = 0;          ///< wall time of the whole step (brush, drag, advance), s
};

/// The simulation, brush, undo stack and render of one painting (see the file comment).
class paint_session {
 public:
  /// A blank canvas with an empty ink simulation. Throws paintsph::config_error on bad settings.
  explicit paint_session(const session_settings& s = {});
  ~paint_session();
  paint_session(const paint_session&) = delete;
  paint_session& operator=(const paint_session&) = delete;

  /// Settings in force.
  [[nodiscard]] const session_settings& settings() const noexcept;

  /// Switches paint: ends the stroke, dries the canvas into the dried layer and starts an empty simulation of
  /// `k` (nothing happens when k is the paint in use).
  void set_paint(paint_kind k);
  /// The paint in use.
  [[nodiscard]] paint_kind paint() const noexcept;
  /// Chooses the pigment of the next strokes (index into pigment_names()); throws config_error when out of range.
  void set_pigment(std::size_t k);
  /// Pigment of the next strokes.
  [[nodiscard]] std::size_t pigment() const noexcept;
  /// Brush radius, m; clamped to the settings' range [spacing, 0.05].
  void set_brush_radius(double r) noexcept;
  /// Brush radius, m.
  [[nodiscard]] double brush_radius() const noexcept;

  /// Starts a stroke of paint at canvas point (u, v) (fractions, clamped to [0, 1]); pushes an undo checkpoint.
  void press_paint(double u, double v);
  /// Grabs the paint within 1.5 brush radii of (u, v) to drag it; pushes an undo checkpoint.
  void press_drag(double u, double v);
  /// Moves the cursor to (u, v): the brush or the grabbed paint follows during the next step().
  void move(double u, double v) noexcept;
  /// Ends the stroke or the drag.
  void release() noexcept;
  /// True while a stroke of paint is being laid.
  [[nodiscard]] bool painting() const noexcept;
  /// True while paint is being dragged.
  [[nodiscard]] bool dragging() const noexcept;

  /// Undoes the newest stroke (see the file comment); false when there is nothing to undo.
  bool undo();
  /// Strokes that undo() can take back.
  [[nodiscard]] std::size_t undo_levels() const noexcept;
  /// Removes all paint (dried layer and simulation) and the undo history; the paint in use stays.
  void clear();

  /// Advances the painting by frame_dt seconds of simulated time: the brush emits, the drag pulls, then the
  /// simulation advances with `limits` (a frame budget; a frame cut short sets step.frame_incomplete).
  frame_report step(double frame_dt, const paintsph::advance_limits& limits = {});

  /// Renders the painting (dried layer + what is on the canvas now) with Kubelka-Munk over the paper: one pixel
  /// per settings().pixel, width() x height(). With `particles`, every paint particle is marked as a dark dot.
  /// The image lives until the next render() call.
  const paintsph::image& render(bool particles = false);
  /// Image width, pixels.
  [[nodiscard]] std::size_t width() const noexcept;
  /// Image height, pixels.
  [[nodiscard]] std::size_t height() const noexcept;
  /// The paper's colour as render() encodes it (8-bit sRGB).
  [[nodiscard]] paintsph::rgba8 paper_colour() const;

  /// Paint particles on the canvas now.
  [[nodiscard]] std::size_t particle_count() const noexcept;
  /// Simulated time of the simulation in use, s.
  [[nodiscard]] double time() const noexcept;
  /// Pigment on the canvas per component, kg: dried layer + the simulation's liquid and paper deposits.
  [[nodiscard]] std::vector<double> pigment_totals() const;
  /// 64-bit hash of the whole state: the paint, the simulation (paintsph::state_hash) and the dried layer.
  [[nodiscard]] std::uint64_t state_hash() const;

  /// Lays a block of paint of the current pigment over canvas fractions [u0, u1] x [v0, v1], `layers`
  /// particle layers thick, resting on the canvas (for benchmarks and tests). Returns the particles added;
  /// throws config_error when the block is empty or would pass settings().max_particles.
  std::size_t add_paint_block(double u0, double v0, double u1, double v1, std::size_t layers);

 private:
  struct impl;
  std::unique_ptr<impl> impl_;
};

}  // namespace paint_app
