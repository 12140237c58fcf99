#pragma once
/// @file
/// step_interval: lets a slow step policy (the paper's absorption, pigment diffusion) step less often than the fluid.
///
/// A policy with an `interval` setting (s) keeps a step_interval and calls run_at_interval() from its apply(): the
/// policy's own step then runs once the sub-steps since its last step add up to the interval (to within 0.1%, so
/// that a frame cut into equal sub-steps adds up), over their sum, with ctx.dt set to that sum for the call. It is
/// meant for processes whose update is exact or sub-cycled for any step (Washburn's l^2 law, explicit diffusion that
/// sub-cycles to its own limit): what changes is only that the fluid is sampled once per interval. The clock is part
/// of the policy's saved state, so a restored run steps at the same sub-steps.

#include "paintsph/config.hpp"

PAINTSPH_NAMESPACE_BEGIN

/// Time waited since a policy's last step.
class step_interval {
 public:
  /// Adds a sub-step of `dt` s. Returns the step to take now, s: `dt` when `interval` <= 0, 0 while the sub-steps since
  /// the last step add up to less than `interval` (to within 0.1%), else their sum (and the clock restarts).
  [[nodiscard]] double advance(double interval, double dt) noexcept {
    if (!(interval > 0)) return dt;
    waited_ += dt;
    if (waited_ < interval * (1 - 1e-3)) return 0;
    const double step = waited_;
    waited_ = 0;
    return step;
  }

  /// Lists the clock for save_state() and restore_state() (core/state_archive.hpp).
  template <class Archive>
  void state(Archive& a) {
    a(waited_);
  }

 private:
  double waited_ = 0;
};

/// Calls step() now when `interval` <= 0; otherwise advances `clock` by ctx.dt and, when the interval is due, calls
/// step() with ctx.dt set to the time since the last step (restored afterwards, also when step() throws).
template <class Ctx, class Step>
void run_at_interval(step_interval& clock, real interval, Ctx& ctx, Step&& step) {
  if (!(interval > 0)) {
    step();
    return;
  }
  const double due = clock.advance(static_cast<double>(interval), static_cast<double>(ctx.dt));
  if (!(due > 0)) return;
  struct restore {
    Ctx& c;
    real dt;
    ~restore() { c.dt = dt; }
  } keep{ctx, ctx.dt};
  ctx.dt = static_cast<real>(due);
  step();
}

PAINTSPH_NAMESPACE_END
