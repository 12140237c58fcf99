#pragma once
/// @file
/// testing::policy_harness: the step_context a simulation hands its policies, built around particles you place,
/// so that a policy can be tested on its own (a force on a sheared lattice, a diffusion law on a static cloud, an
/// absorption law on one contact) without a simulation around it. It computes what basic_simulation computes
/// before the policies run: neighbour lists within the support, boundary volumes as the builder does, and the SPH
/// density sum with the same terms. docs/writing_a_policy.md, "Testing a policy", shows its use.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "paintsph/builder.hpp"
#include "paintsph/core/boundary_set.hpp"
#include "paintsph/core/kernels.hpp"
#include "paintsph/core/materials.hpp"
#include "paintsph/core/particle_set.hpp"
#include "paintsph/neighbor/pair_sums.hpp"
#include "paintsph/neighbor/uniform_grid.hpp"
#include "paintsph/step_context.hpp"
#include "paintsph/step_report.hpp"

PAINTSPH_NAMESPACE_BEGIN

namespace testing {

/// Particles, materials and the per-sub-step arrays of one step_context, owned by the harness.
/// Kernel and Neighbor are the bundle's kernel and neighbour search (the defaults are the library's).
template <class Kernel = kernels::cubic_spline, class Neighbor = neighbor::uniform_grid>
class policy_harness {
 public:
  using context_type = step_context<Kernel>;  ///< what a policy's apply() / solve() receives

  /// Particles of `particle_spacing` (m, in [1e-6, 10]) carrying `pigments` concentrations each (at most 64); the kernel
  /// support is 2 spacings, as in a simulation. Throws config_error ("policy_harness.spacing", ...) when out of range.
  explicit policy_harness(real particle_spacing, std::size_t pigments = 0)
      : spacing(checked_spacing(particle_spacing)), kernel(real(2) * particle_spacing), fluid(checked_pigments(pigments)) {
    boundary.pigment_count = pigments;
  }

  real spacing;                                 ///< particle spacing, m
  Kernel kernel;                                ///< smoothing kernel, support h = 2 spacing
  particle_set fluid;                           ///< fluid particles (densities are set by refresh())
  boundary_set boundary;                        ///< wall and paper particles (volumes are set by refresh())
  std::vector<fluid_material> materials;        ///< indexed by fluid.materials()
  std::vector<paper_material> papers;           ///< indexed by boundary.papers
  Neighbor fluid_search;                        ///< the search over the fluid positions (refresh())
  neighbor::neighbor_lists fluid_neighbors;     ///< fluid -> fluid within h, self excluded (refresh())
  neighbor::neighbor_lists boundary_neighbors;  ///< fluid -> boundary within h (refresh())
  std::vector<vec3> acceleration;               ///< per fluid particle, m/s^2; refresh() zeroes it
  std::vector<std::uint8_t> remove;             ///< removal flags a policy sets; refresh() clears them
  step_report report;                           ///< what the policies add to
  aabb domain{vec3::Zero(), vec3::Zero()};      ///< the particles' bounds inflated by 2 h (refresh()), m

  /// Adds a fluid material, validated like the builder's fluid[i] (config_error "material[i].<field>"); returns its
  /// index. Its per-material parameters are checked against the policies attached so far, if any (attach() checks
  /// the materials added before it).
  std::uint16_t add_material(const fluid_material& m) {
    const std::string where = "material[" + std::to_string(materials.size()) + "]";
    m.validate(where);
    fluid_material checked = m;
    if (!declared_.empty()) detail::resolve_material_parameters(checked, declared_, where);
    materials.push_back(std::move(checked));
    return static_cast<std::uint16_t>(materials.size() - 1);
  }
  /// Adds a paper material (validated: config_error "paper[i].<field>"); returns its index.
  std::uint16_t add_paper(const paper_material& p) {
    p.validate("paper[" + std::to_string(papers.size()) + "]");
    papers.push_back(p);
    return static_cast<std::uint16_t>(papers.size() - 1);
  }
  /// Adds a fluid particle at `x` (m) of material `material` with velocity `v` (m/s): the builder's calibrated mass
  /// for the spacing and the material's initial concentrations. Returns its index.
  std::size_t add_fluid(const vec3& x, std::uint16_t material, const vec3& v = vec3::Zero()) {
    const fluid_material& m = materials.at(material);
    const std::size_t i = fluid.add(x, calibrated_mass(kernel, spacing, m.rest_density), material);
    fluid.velocities()[i] = v;
    const auto c = fluid.concentration(i);
    for (std::size_t q = 0; q < c.size() && q < m.concentrations.size(); ++q) c[q] = m.concentrations[q];
    return i;
  }
  /// Adds a boundary particle at `x` (m): a wall, or paper of material `paper`. Returns its index.
  std::size_t add_boundary(const vec3& x, boundary_kind kind = boundary_kind::wall, std::uint16_t paper = 0) {
    boundary.add(x, kind, paper);
    return boundary.size() - 1;
  }

  /// Prepares `policy` as build() does: checks its settings, checks the materials' per-material parameters against
  /// what the policies attached so far declare and fills in the defaults (config_error naming the field), and lets
  /// the policy add its per-particle fields (its add_fields() member). To test several policies together, attach
  /// one policy_list of them.
  template <class Policy>
  void attach(Policy& policy) {
    detail::validate_settings(policy.settings);
    detail::collect_material_parameters<Policy>(declared_);
    detail::validate_parameter_specs(declared_);
    for (std::size_t i = 0; i < materials.size(); ++i)
      detail::resolve_material_parameters(materials[i], declared_, "material[" + std::to_string(i) + "]");
    if constexpr (requires { policy.add_fields(fluid); }) policy.add_fields(fluid);
  }

  /// What basic_simulation computes before the policies run, for the current positions: the domain, the
  /// neighbour lists, the boundary volumes (as build() does), the densities (the same sum as the simulation's),
  /// and zeroed accelerations and removal flags.
  void refresh() {
    const real h = kernel.support();
    if (fluid.size() + boundary.size() > 0) {
      aabb box{vec3::Constant(std::numeric_limits<real>::max()), vec3::Constant(std::numeric_limits<real>::lowest())};
      for (const vec3& p : fluid.positions()) box = {box.lo.cwiseMin(p), box.hi.cwiseMax(p)};
      for (const vec3& p : boundary.positions) box = {box.lo.cwiseMin(p), box.hi.cwiseMax(p)};
      domain = box.inflated(real(2) * h);
    }
    fluid_search.index(fluid.positions(), h, domain);
    fluid_search.build_self_lists(fluid_neighbors);
    if (boundary.size() > 0) {
      detail::compute_boundary_volumes<Neighbor>(boundary, kernel, spacing, domain, neighbor::periodic_box{});
      Neighbor boundary_grid;
      boundary_grid.index(boundary.positions, h, domain);
      boundary_grid.build_query_lists(fluid.positions(), boundary_neighbors);
    } else {
      boundary_neighbors.offsets.assign(fluid.size() + 1, 0);
      boundary_neighbors.indices.clear();
    }
    neighbor::sph_density(kernel, neighbor::periodic_box{}, neighbor::density_inputs_of(context(0), fluid.positions()), fluid.densities());
    acceleration.assign(fluid.size(), vec3::Zero());
    remove.assign(fluid.size(), 0);
  }

  /// The context of a sub-step of `dt` (s) starting at `time` (s) under `gravity` (m/s^2). It refers to the
  /// harness's members: call refresh() after moving or adding particles, then take a new context.
  [[nodiscard]] context_type context(real dt, real time = 0, const vec3& gravity = vec3::Zero()) {
    return context_type{fluid, boundary, fluid_neighbors, boundary_neighbors, materials, papers, kernel, acceleration, remove, dt, spacing,
                        time,  gravity,  report};
  }

  /// Total pigment q over the fluid, sum m_i c_i, kg (accumulated in double).
  [[nodiscard]] double pigment_total(std::size_t q) const {
    double t = 0;
    for (std::size_t i = 0; i < fluid.size(); ++i)
      t += static_cast<double>(fluid.masses()[i]) * static_cast<double>(fluid.concentration(i)[q]);
    return t;
  }

 private:
  std::vector<material_parameter_spec> declared_;  // what the attached policies declare

  static real checked_spacing(real s) {
    validate::in_range("policy_harness.spacing", s, real(1e-6), real(10));
    return s;
  }
  static std::size_t checked_pigments(std::size_t k) {
    validate::in_range("policy_harness.pigments", k, std::size_t{0}, std::size_t{64});
    return k;
  }
};

}  // namespace testing

PAINTSPH_NAMESPACE_END
