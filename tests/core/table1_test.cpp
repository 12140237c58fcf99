// table1: the paper's liquids mapped to SI by one rule (core/table1.hpp), and the scenes use that rule.
#include <catch2/catch.hpp>

#include "paintsph/core/table1.hpp"
#include "paintsph/forces/elasticity.hpp"
#include "scenes/flower.hpp"
#include "scenes/logo.hpp"
#include "scenes/pollock.hpp"

namespace ps = paintsph;
using ps::real;

namespace {
// The fields the mapping sets, equal between two materials.
void check_same_mapping(const ps::fluid_material& a, const ps::fluid_material& b) {
  CHECK(a.rest_density == b.rest_density);
  CHECK(a.kinematic_viscosity == b.kinematic_viscosity);
  CHECK(a.dynamic_viscosity == b.dynamic_viscosity);
  CHECK(a.elasticity == b.elasticity);
  CHECK(a.diffusivity_weight == b.diffusivity_weight);
  CHECK(a.surface_tension == b.surface_tension);
}
}  // namespace

TEST_CASE("table1: the paper's units map to SI by one rule", "[table1]") {
  const ps::fluid_material p = ps::table1::material(ps::table1::pollock_binder);
  CHECK(p.kinematic_viscosity == Approx(0.08));  // mu_v = 80 Pa s / 1000 kg/m^3
  CHECK(p.dynamic_viscosity == Approx(80));
  CHECK(p.elasticity == Approx(1.0));           // mu_e = 1000 Pa / 1000 kg/m^3
  CHECK(p.diffusivity_weight == Approx(1e-9));  // 0.001 x 1e-6 m^3/s
  CHECK(p.surface_tension == Approx(0.028));
  CHECK(p.absorbable_fraction == Approx(ps::table1::binder_absorbable_fraction));  // r_c = 0: a binder

  const ps::fluid_material s = ps::table1::material(ps::table1::flower_solvent);
  CHECK(s.kinematic_viscosity == Approx(0.005));
  CHECK(s.diffusivity_weight == Approx(5e-8));
  CHECK(s.absorbable_fraction == 1);  // r_c > 0: the paper absorbs it
  CHECK(ps::table1::sheet_capillary_radius({ps::table1::flower_binder, ps::table1::flower_solvent}) == Approx(2.5e-4));
  CHECK(ps::table1::sheet_capillary_radius({ps::table1::pollock_binder}) == 0);  // canvas: nothing soaks in
  for (const auto& l : {ps::table1::pollock_binder, ps::table1::flower_binder, ps::table1::flower_solvent, ps::table1::logo_paint,
                        ps::table1::logo_solvent})
    ps::table1::material(l).validate(l.name);
}

TEST_CASE("table1: the viscosity floor raises water only, and only at coarse spacings", "[table1]") {
  // 0.75 s sqrt(g s): 9.7e-5 m^2/s at 1.2 mm, below every Table 1 viscosity at the spacings the scenes use.
  CHECK(ps::table1::viscosity_floor(real(1.2e-3)) == Approx(9.7e-5).epsilon(0.01));
  CHECK(ps::table1::material(ps::table1::logo_solvent, real(1.2e-3)).kinematic_viscosity == Approx(9.7e-5).epsilon(0.01));
  CHECK(ps::table1::material(ps::table1::logo_solvent).kinematic_viscosity == Approx(1e-6));
  CHECK(ps::table1::material(ps::table1::logo_solvent, real(1.2e-3)).dynamic_viscosity == Approx(1e-3));  // absorption keeps water's
  for (const real s : {real(5e-4), real(1.2e-3), real(2.5e-3)}) {
    CHECK(ps::table1::material(ps::table1::flower_solvent, s).kinematic_viscosity == Approx(0.005));
    CHECK(ps::table1::material(ps::table1::pollock_binder, s).kinematic_viscosity == Approx(0.08));
  }
  CHECK(ps::table1::viscosity_floor(0) == 0);
}

TEST_CASE("table1: every scene builds its liquids with the one mapping", "[table1]") {
  const ps::fluid_material mapped = ps::table1::material(ps::table1::pollock_binder);
  check_same_mapping(ps::scenes::pollock_binder(), mapped);
  check_same_mapping(ps::scenes::pollock{}.paint(0), mapped);

  const ps::scenes::flower flower;
  check_same_mapping(flower.solvent(), ps::table1::material(ps::table1::flower_solvent, flower.spacing));
  check_same_mapping(flower.binder(flower.petal_pigment, "petal"), ps::table1::material(ps::table1::flower_binder, flower.spacing));
  CHECK(flower.binder(flower.petal_pigment, "petal").absorbable_fraction == ps::table1::binder_absorbable_fraction);

  const ps::scenes::logo_into_solvent logo;
  check_same_mapping(logo.solvent(), ps::table1::material(ps::table1::logo_solvent, logo.spacing));
  check_same_mapping(logo.binder(), ps::table1::material(ps::table1::logo_paint, logo.spacing));
  CHECK(logo.solvent().kinematic_viscosity == ps::table1::viscosity_floor(logo.spacing));  // water, raised to the floor
}
