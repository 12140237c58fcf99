// Pigment is conserved by the diffusion update over long runs in the float build (issue 19, items 4 and 5): a
// tray of paint, half of it pigmented at c = 0.25, diffusing for 20,000 sub-steps under fick and curvature_fick.
// Without the carried rounding remainder ("diffusion.remainder") the float update created pigment: 2.2e-5 of it
// over 1e5 sub-steps in the Pollock scene (docs/validation.md, "Soak and stress"), and in this test 1.5e-5 (fick)
// and 6.4e-6 (curvature_fick) over 20,000 sub-steps; with it, 6.3e-10 and 1.8e-9. (Over 10,000 sub-steps the plain
// update drifted 2.0e-6 and 4.0e-7, so a shorter run would not tell curvature_fick's fix from no fix.)
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include "paintsph/paintsph.hpp"

namespace ps = paintsph;
using ps::real;
using ps::vec3;

namespace {
double pigment(const ps::particle_set& p) {
  double total = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (const real c : p.concentration(i)) total += static_cast<double>(p.masses()[i]) * static_cast<double>(c);
  return total;
}

template <class Diffusion>
double drift_after(std::size_t substeps) {
  using bundle = ps::policies<>::with_diffusion<Diffusion>;
  ps::fluid_material dark, clear;
  dark.kinematic_viscosity = clear.kinematic_viscosity = real(1e-3);
  dark.diffusivity = clear.diffusivity = real(1e-4);
  dark.diffusivity_weight = clear.diffusivity_weight = real(2e-6);  // curvature_fick's omega_D
  dark.concentrations = {real(0.25), real(0.05)};
  clear.concentrations = {real(0), real(0)};
  ps::simulation_settings settings;
  settings.spacing = real(0.01);
  settings.fixed_dt = real(1e-3);
  settings.gravity = vec3::Zero();  // at rest: the test is the diffusion, not the flow
  auto sim = ps::simulation_builder<bundle>{}
                 .settings(settings)
                 .add_wall(ps::shapes::container(vec3(0, 0, 0), vec3(real(0.08), real(0.08), real(0.08)), real(0.03)))
                 .add_fluid(dark, ps::shapes::box(vec3(0, 0, 0), vec3(real(0.04), real(0.04), real(0.08))))
                 .add_fluid(clear, ps::shapes::box(vec3(real(0.04), 0, 0), vec3(real(0.08), real(0.04), real(0.08))))
                 .build();
  const double before = pigment(sim.particles());
  (void)sim.advance(static_cast<double>(substeps) * 1e-3);
  return (pigment(sim.particles()) - before) / before;
}
}  // namespace

TEST_CASE("diffusion: pigment is conserved to 1e-6 over 20,000 float sub-steps", "[diffusion][drift][long]") {
  const double fick = drift_after<ps::diffusion::fick>(20000);
  const double curvature = drift_after<ps::diffusion::curvature_fick>(20000);
  std::printf("pigment drift over 20,000 sub-steps: fick %.2e, curvature_fick %.2e\n", fick, curvature);
  CHECK(std::abs(fick) < 1e-6);
  CHECK(std::abs(curvature) < 1e-6);
}
