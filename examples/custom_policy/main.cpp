// A user-written force and a user-written diffusion law in a policy bundle (docs/writing_a_policy.md): a wind that
// pulls the paint's surface toward a wind speed, and pigment diffusion with one constant diffusivity in the
// conservative pair form. Both go through the public contract only: settings_type and settings, `enabled`,
// apply(step_context&), max_dt(step_context), a per-material parameter (material_parameters()) and, for state carried
// between sub-steps, state(Archive&).
//
//   custom_policy [--frames N]     (default 60 frames of 1/60 s)
//
// Prints the pigment total at the start and the end and the paint's mean drift, and exits non-zero if the pigment
// is not conserved to 1e-5 relative or the wind did not move the paint downwind.
#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <fmt/core.h>

#include <paintsph/paintsph.hpp>

namespace ps = paintsph;
using ps::real;
using ps::vec3;

/// A user's force: drag toward a wind velocity on the particles near the free surface (fewer neighbours than in the
/// bulk), a = k (u_wind - v), with the coupling k a per-material parameter ("wind_coupling", 1/s) that each material
/// may set (fluid_material::parameters; build() checks it and gives the materials that leave it out the default).
/// It goes in a force slot (here the surface-tension slot, which the bundle leaves free).
struct wind {
  struct settings_type {
    vec3 velocity = vec3(real(0.5), 0, 0);  ///< wind speed, m/s
    real surface_fraction = real(0.8);      ///< a particle with fewer than this fraction of the bulk's neighbours is at the surface
    /// Throws config_error when out of range (the builder calls it).
    void validate() const {
      ps::validate::finite("wind.velocity", velocity);
      ps::validate::in_range("wind.surface_fraction", surface_fraction, real(0), real(1));
    }
  };
  static constexpr bool enabled = true;  ///< the simulation calls it every sub-step
  settings_type settings;                ///< set through the builder: builder.surface_tension(wind::settings_type{...})

  /// The per-material parameter this force reads: name, default, valid range, unit.
  static constexpr std::array<ps::material_parameter_spec, 1> material_parameters() {
    return {{{"wind_coupling", real(20), real(0), real(1e4), "1/s"}}};
  }

  /// Adds k (u - v) to the acceleration of surface particles. Parallel over particles; each call writes only its own slot.
  template <class Ctx>
  void apply(Ctx& ctx) const {
    const auto v = ctx.fluid.velocities();
    const auto mat = ctx.fluid.materials();
    const std::size_t bulk = 30;  // neighbours of a particle inside a lattice with h = 2 spacings (cubic spline): 32
    ps::parallel_for_each(ctx.fluid.size(), [&](std::size_t i) {
      const std::size_t n = ctx.fluid_neighbors.of(i).size() + ctx.boundary_neighbors.of(i).size();
      if (static_cast<real>(n) < settings.surface_fraction * static_cast<real>(bulk))
        ctx.acceleration[i] += ctx.materials[mat[i]].parameter("wind_coupling") * (settings.velocity - v[i]);
    });
  }
  /// Explicit drag is stable for dt < 1 / k, with the largest k of the materials.
  template <class Ctx>
  [[nodiscard]] real max_dt(const Ctx& ctx) const {
    real k = 0;
    for (const ps::fluid_material& m : ctx.materials) k = std::max(k, m.parameter("wind_coupling"));
    return k > 0 ? real(0.5) / k : ps::no_dt_limit;
  }
};

/// A user's diffusion law: dc_i/dt = sum_j (m_j / rho_ij) 2 D (c_j - c_i) (x_ij . grad W_ij) / (r^2 + 0.01 h^2)
/// with rho_ij the pair's mean density, so each pair's exchange is equal and opposite and the pigment mass
/// sum m_i c_i is conserved exactly (up to rounding). Gathered per particle into scratch, then applied.
class constant_fick {
 public:
  struct settings_type {
    real diffusivity = real(2e-4);  ///< D, m^2/s (large, so that the example shows mixing within a second)
    /// Throws config_error when out of range.
    void validate() const { ps::validate::in_range("constant_fick.diffusivity", diffusivity, real(0), real(1)); }
  };
  static constexpr bool enabled = true;  ///< runs after integration every sub-step
  settings_type settings;                ///< set through builder.diffusion(constant_fick::settings_type{...})

  /// Moves pigment between neighbours over ctx.dt.
  template <class Ctx>
  void apply(Ctx& ctx) {
    auto& f = ctx.fluid;
    const std::size_t k = f.pigment_count(), n = f.size();
    if (k == 0 || n == 0) return;
    const auto x = f.positions();
    const auto m = f.masses();
    const auto rho = f.densities();
    const real h = ctx.kernel.support(), eps = real(0.01) * h * h, two_d = 2 * settings.diffusivity;
    delta_.assign(n * k, real(0));  // kept between calls: no allocation once it has grown
    ps::parallel_for_each(n, [&](std::size_t i) {
      const auto ci = f.concentration(i);
      for (const std::uint32_t j : ctx.fluid_neighbors.of(i)) {
        const vec3 d = ctx.separation(x[i], x[j]);
        const real w = m[j] / (real(0.5) * (rho[i] + rho[j])) * two_d * d.dot(ctx.kernel.gradient(d)) / (d.squaredNorm() + eps);
        const auto cj = f.concentration(j);
        for (std::size_t q = 0; q < k; ++q) delta_[i * k + q] -= w * (cj[q] - ci[q]);  // x_ij . grad W <= 0
      }
    });
    ps::parallel_for_each(n, [&](std::size_t i) {
      const auto ci = f.concentration(i);
      for (std::size_t q = 0; q < k; ++q) ci[q] += ctx.dt * delta_[i * k + q];
    });
  }
  /// The explicit pair form is stable for dt <= 0.1 h^2 / D.
  template <class Ctx>
  [[nodiscard]] real max_dt(const Ctx& ctx) const {
    const real h = ctx.kernel.support();
    return settings.diffusivity > 0 ? real(0.1) * h * h / settings.diffusivity : ps::no_dt_limit;
  }

 private:
  std::vector<real> delta_;  // scratch, not state: nothing to save in a checkpoint, so no state() member
};

// The bundle: the defaults with two slots replaced.
using bundle = ps::policies<>::with_diffusion<constant_fick>::with_surface_tension<wind>;

namespace {
double pigment_total(const ps::particle_set& p) {
  double s = 0;
  for (std::size_t i = 0; i < p.size(); ++i) s += static_cast<double>(p.masses()[i]) * static_cast<double>(p.concentration(i)[0]);
  return s;
}
double mean_x(const ps::particle_set& p) {
  double s = 0;
  for (const vec3& x : p.positions()) s += static_cast<double>(x.x());
  return p.size() > 0 ? s / static_cast<double>(p.size()) : 0;
}
}  // namespace

int main(int argc, char** argv) {
  int frames = 60;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--frames" && a + 1 < argc) {
      frames = std::atoi(argv[++a]);
      if (frames < 1 || frames > 100000) {
        fmt::print(stderr, "custom_policy: --frames {} is out of range [1, 100000]\n", argv[a]);
        return 2;
      }
    } else {
      fmt::print(stderr, "usage: custom_policy [--frames N]\n");
      return 2;
    }
  }
  // A tray of paint at 1 cm: the left half pigmented, the right half clear.
  ps::fluid_material dark, clear;
  dark.name = "dark";
  dark.kinematic_viscosity = clear.kinematic_viscosity = real(1e-3);
  dark.concentrations = {real(1)};
  dark.parameters = {{"wind_coupling", real(40)}};  // the dark paint catches the wind twice as much; clear keeps 20
  clear.concentrations = {real(0)};
  const real s = real(0.01);
  auto sim = ps::simulation_builder<bundle>{}
                 .spacing(s)
                 .add_wall(ps::shapes::container(vec3(0, 0, 0), vec3(real(0.4), real(0.1), real(0.1)), 3 * s))
                 .add_fluid(dark, ps::shapes::box(vec3(0, 0, 0), vec3(real(0.1), real(0.04), real(0.1))))
                 .add_fluid(clear, ps::shapes::box(vec3(real(0.1), 0, 0), vec3(real(0.2), real(0.04), real(0.1))))
                 .build();
  const double pigment0 = pigment_total(sim.particles()), x0 = mean_x(sim.particles());
  ps::step_report all;
  for (int f = 0; f < frames; ++f) {
    const ps::step_report r = sim.advance(1.0 / 60);
    all.substeps += r.substeps;
    if (r.any_flag()) fmt::print("frame {}: flagged\n", f);
  }
  const double pigment1 = pigment_total(sim.particles()), x1 = mean_x(sim.particles());
  const double drift = (pigment1 - pigment0) / pigment0;
  fmt::print("custom_policy: {} particles, {} frames in {} sub-steps\n", sim.particles().size(), frames, all.substeps);
  fmt::print("  pigment m c: {:.9g} -> {:.9g} (relative change {:.2e})\n", pigment0, pigment1, drift);
  fmt::print("  mean x of the paint: {:.4f} -> {:.4f} m (the wind blows toward +x)\n", x0, x1);
  const bool ok = std::abs(drift) < 1e-5 && x1 > x0;
  fmt::print("{}\n", ok ? "custom_policy: ok" : "custom_policy: FAILED");
  return ok ? 0 : 1;
}
