// Bad-input corpus, part 1: the builder, scene settings, materials and papers, shapes, and the settings of
// every policy. Each case must throw a config_error naming the field, the value and the valid range; the
// builder is left as it was (build() is const), which the last check of each table shows by building it.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "bad_input.hpp"
#include "paintsph/absorption/lucas_washburn.hpp"
#include "paintsph/absorption/paper_map.hpp"
#include "paintsph/builder.hpp"
#include "paintsph/core/table1.hpp"
#include "paintsph/diffusion/curvature_fick.hpp"
#include "paintsph/diffusion/fick.hpp"
#include "paintsph/forces/clavet_springs.hpp"
#include "paintsph/forces/clavet_viscosity.hpp"
#include "paintsph/forces/elasticity.hpp"
#include "paintsph/forces/implicit_viscosity.hpp"
#include "paintsph/forces/surface_tension.hpp"
#include "paintsph/pressure/clavet_relaxation.hpp"
#include "paintsph/pressure/dfsph.hpp"
#include "paintsph/pressure/wcsph.hpp"
#include "scenes/flower.hpp"
#include "scenes/logo.hpp"
#include "scenes/painting.hpp"
#include "scenes/pollock.hpp"
#include "scenes/viscoelastic_blobs.hpp"

namespace ps = paintsph;
using bad_input::bad_case;
using bad_input::pinf;
using bad_input::qnan;
using ps::real;
using ps::vec3;

namespace {

constexpr real s = real(0.01);  // spacing of the good scene, m

// A good scene: 4 x 4 x 4 fluid particles in a container, so each case spoils exactly one thing.
template <class P = ps::policies<>>
ps::simulation_builder<P> good_scene() {
  ps::simulation_builder<P> b;
  b.spacing(s).add_fluid(ps::fluid_material{}, ps::shapes::box(vec3::Zero(), vec3(4 * s, 4 * s, 4 * s)));
  b.add_wall(ps::shapes::container(vec3::Zero(), vec3(4 * s, 6 * s, 4 * s), 2 * s));
  return b;
}

// A case that spoils the good scene with `spoil` and expects build() to reject it.
template <class P = ps::policies<>, class F>
std::function<void()> build_with(F spoil) {
  return [spoil] {
    auto b = good_scene<P>();
    spoil(b);
    (void)b.build();
  };
}

using builder = ps::simulation_builder<>;

std::function<void()> with_settings(std::function<void(ps::simulation_settings&)> edit) {
  return build_with([edit](builder& b) {
    ps::simulation_settings st;
    st.spacing = s;
    edit(st);
    b.settings(st);
  });
}

std::function<void()> with_fluid(std::function<void(ps::fluid_material&)> edit) {
  return build_with([edit](builder& b) {
    ps::fluid_material m;
    edit(m);
    b.add_fluid(m, ps::shapes::box(vec3(0, 4 * s, 0), vec3(4 * s, 5 * s, 4 * s)));
  });
}

std::function<void()> with_paper(std::function<void(ps::paper_material&)> edit) {
  return build_with([edit](builder& b) {
    ps::paper_material m;
    edit(m);
    b.add_paper(m, ps::shapes::box(vec3(-4 * s, -4 * s, -4 * s), vec3(8 * s, -2 * s, 8 * s)));
  });
}

std::size_t particle_count(const builder& b) { return b.build().particles().size(); }

}  // namespace

TEST_CASE("bad input: scene settings and builder calls") {
  const std::vector<bad_case> cases = {
      {"spacing NaN", build_with([](builder& b) { b.spacing(qnan); }), "settings.spacing", "nan", "[1e-06, 10]"},
      {"spacing zero", build_with([](builder& b) { b.spacing(0); }), "settings.spacing", "= 0 ", "[1e-06, 10]"},
      {"spacing negative", build_with([](builder& b) { b.spacing(-s); }), "settings.spacing", "-0.01"},
      {"spacing 100 m", build_with([](builder& b) { b.spacing(100); }), "settings.spacing", "100"},
      {"spacing infinite", build_with([](builder& b) { b.spacing(pinf); }), "settings.spacing", "inf"},
      {"smoothing ratio 1", build_with([](builder& b) { b.smoothing_ratio(1); }), "settings.smoothing_ratio", "= 1 ", "[1.2, 4]"},
      {"smoothing ratio NaN", build_with([](builder& b) { b.smoothing_ratio(qnan); }), "settings.smoothing_ratio", "nan"},
      {"gravity NaN", build_with([](builder& b) { b.gravity(vec3(0, qnan, 0)); }), "settings.gravity", "nan", "finite"},
      {"gravity infinite", build_with([](builder& b) { b.gravity(vec3(pinf, 0, 0)); }), "settings.gravity", "inf"},
      {"cfl zero", with_settings([](auto& st) { st.cfl = 0; }), "settings.cfl", "= 0 "},
      {"cfl 2", with_settings([](auto& st) { st.cfl = 2; }), "settings.cfl", "= 2 "},
      {"force factor NaN", with_settings([](auto& st) { st.force_factor = qnan; }), "settings.force_factor", "nan"},
      {"max_dt zero", with_settings([](auto& st) { st.max_dt = 0; }), "settings.max_dt", "= 0 "},
      {"min_dt above max_dt", with_settings([](auto& st) { st.min_dt = real(0.01); }), "settings.min_dt", "0.01", "0.005"},
      {"fixed_dt negative", with_settings([](auto& st) { st.fixed_dt = -1; }), "settings.fixed_dt", "-1"},
      {"min_substep_fraction zero", with_settings([](auto& st) { st.min_substep_fraction = 0; }), "settings.min_substep_fraction", "= 0 "},
      {"max_substeps zero", with_settings([](auto& st) { st.max_substeps = 0; }), "settings.max_substeps", "= 0 "},
      {"max_particles zero", with_settings([](auto& st) { st.max_particles = 0; }), "settings.max_particles", "= 0 "},
      {"periodic without a domain", build_with([](builder& b) { b.periodic(true, false, false); }), "settings.periodic[0] (x)",
       "extent of 0 m"},
      {"jitter 0.6", build_with([](builder& b) { b.jitter(real(0.6)); }), "builder.jitter", "0.6", "[0, 0.49]"},
      {"jitter NaN", build_with([](builder& b) { b.jitter(qnan); }), "builder.jitter", "nan"},
      {"no fluid", [] { (void)builder{}.spacing(s).build(); }, "builder.fluids", "none"},
      {"65 pigments", build_with([](builder& b) { b.pigments(65); }), "builder.pigments", "65", "[0, 64]"},
      {"more concentrations than pigments", build_with([](builder& b) {
         ps::fluid_material m;
         m.concentrations = {real(0.5), real(0.5)};
         b.pigments(1).add_fluid(m, ps::shapes::box(vec3(0, 4 * s, 0), vec3(4 * s, 5 * s, 4 * s)));
       }),
       "fluid[1].concentrations", "2 values", "pigments = 1"},
      {"fluid velocity NaN",
       build_with([](builder& b) { b.add_fluid({}, ps::shapes::box(vec3(0, 4 * s, 0), vec3(4 * s, 5 * s, 4 * s)), vec3(qnan, 0, 0)); }),
       "fluid[1].velocity", "nan"},
      {"domain NaN", build_with([](builder& b) {
         b.domain({vec3(qnan, 0, 0), vec3(1, 1, 1)});
       }),
       "settings.domain.lo", "nan"},
      {"domain inverted on x", build_with([](builder& b) {
         b.domain({vec3(1, -1, -1), vec3(-1, 1, 1)});
       }),
       "settings.domain (x axis)", "an extent of -2 m", "hi - lo >= the spacing 0.01 m"},
      {"domain thinner than the spacing",
       [] {
         (void)builder{}
             .spacing(s)
             .domain({vec3(0, 0, 0), vec3(1, real(0.004), 1)})
             .add_fluid({}, ps::shapes::points({vec3(real(0.5), real(0.002), real(0.5))}))
             .build();
       },
       "settings.domain (y axis)", "an extent of 0.004 m", "the spacing 0.01 m"},
      {"domain half inverted through settings()", with_settings([](auto& st) {
         st.domain = {vec3(-1, -1, -1), vec3(1, -2, 1)};
       }),
       "settings.domain (y axis)", "an extent of -1 m"},
      {"domain of too many grid cells", build_with([](builder& b) {
         b.domain({vec3(-1e4, -1e4, -1e4), vec3(1e4, 1e4, 1e4)});
       }),
       "settings.domain", "extent (20000, 20000, 20000) m", "grid cells"},
      {"fluid outside the domain", build_with([](builder& b) {
         b.domain({vec3(-1, -1, -1), vec3(real(0.02), 1, 1)});
       }),
       "fluid[0].shape", "a particle at", "inside settings.domain"},
      {"1e9 particles", [] { (void)builder{}.spacing(real(1e-3)).add_fluid({}, ps::shapes::box(vec3::Zero(), vec3(1, 1, 1))).build(); },
       "fluid[0] (box)", "1e+09 lattice points", "settings.max_particles = 100000000"},
      {"more wall particles than max_particles", with_settings([](auto& st) { st.max_particles = 100; }), "wall[0] (container)",
       "particles beside 64", "settings.max_particles = 100"},
      {"more point particles than max_particles", with_settings([](auto& st) { st.max_particles = 10; }), "fluid[0] (box)",
       "64 lattice points", "settings.max_particles = 10"},
  };
  const std::size_t n = bad_input::run<ps::config_error>(cases);
  CHECK(n >= 30);
  CHECK(particle_count(good_scene()) > 0);  // the good scene (and so every builder above before its spoiling) builds
}

TEST_CASE("bad input: shapes") {
  const std::vector<bad_case> cases = {
      {"container with a negative wall", [] { (void)ps::shapes::container(vec3::Zero(), vec3(1, 1, 1), real(-0.01)); }, "container.wall",
       "-0.01", ">= 0"},
      {"container with a NaN wall", [] { (void)ps::shapes::container(vec3::Zero(), vec3(1, 1, 1), qnan); }, "container.wall", "nan"},
      {"container with an infinite wall", [] { (void)ps::shapes::container(vec3::Zero(), vec3(1, 1, 1), pinf); }, "container.wall", "inf"},
      {"container wall of 1e9 layers",
       build_with([](builder& b) { b.add_wall(ps::shapes::container(vec3::Zero(), vec3(s, s, s), real(1e7))); }), "container.wall",
       "1e+09 layers", "shapes::max_points"},
      {"container of 2e9 wall points",
       [] { (void)ps::shapes::sample(ps::shapes::container(vec3::Zero(), vec3(20, 20, 20), real(1e-3)), real(1e-3)); }, "container",
       "wall points", "shapes::max_points = 100000000"},
      {"sampling 1e12 lattice points", [] { (void)ps::shapes::sample(ps::shapes::sphere(vec3::Zero(), 5), real(1e-3)); }, "sphere",
       "1e+12 lattice points", "shapes::max_points"},
      {"sampling at spacing zero", [] { (void)ps::shapes::sample(ps::shapes::box(vec3::Zero(), vec3(1, 1, 1)), 0); },
       "shapes::sample.spacing", "= 0 ", "> 0"},
      {"sampling at a NaN spacing", [] { (void)ps::shapes::sample(ps::shapes::box(vec3::Zero(), vec3(1, 1, 1)), qnan); },
       "shapes::sample.spacing", "nan"},
      {"sampling with jitter 0.5", [] { (void)ps::shapes::sample(ps::shapes::box(vec3::Zero(), vec3(1, 1, 1)), s, real(0.5)); },
       "shapes::sample.jitter", "0.5", "[0, 0.49]"},
      {"sampling a NaN box", [] { (void)ps::shapes::sample(ps::shapes::box(vec3(qnan, 0, 0), vec3(1, 1, 1)), s); }, "box.bounds.lo", "nan"},
      {"box thinner than the spacing", build_with([](builder& b) { b.add_wall(ps::shapes::box(vec3::Zero(), vec3(1, real(0.001), 1))); }),
       "wall[1] (box)", "smallest extent 0.001 m", "at least the spacing 0.01 m"},
      {"box with hi below lo", build_with([](builder& b) { b.add_wall(ps::shapes::box(vec3(1, 1, 1), vec3::Zero())); }), "wall[1] (box)",
       "smallest extent -1 m"},
      {"sphere of negative radius", build_with([](builder& b) { b.add_fluid({}, ps::shapes::sphere(vec3::Zero(), -1)); }),
       "fluid[1] (sphere)", "smallest extent -2 m"},
      {"sphere at NaN", build_with([](builder& b) { b.add_fluid({}, ps::shapes::sphere(vec3(qnan, 0, 0), s)); }), "fluid[1].bounds.lo",
       "nan"},
      {"cylinder of NaN height", build_with([](builder& b) { b.add_fluid({}, ps::shapes::cylinder(vec3::Zero(), s, qnan)); }),
       "fluid[1].bounds.hi", "nan"},
      {"shape holding no lattice point", build_with([](builder& b) {
         ps::shape never = ps::shapes::box(vec3::Zero(), vec3(s, s, s));
         never.name = "never";
         never.inside = [](const vec3&) { return false; };
         b.add_fluid({}, never);
       }),
       "fluid[1] (never)", "0 particles", "at least one lattice point"},
      {"points shape with a NaN point", build_with([](builder& b) { b.add_fluid({}, ps::shapes::points({vec3(0, qnan, 0)})); }),
       "points.points[0]", "nan"},
      {"empty union", build_with([](builder& b) { b.add_wall(ps::shapes::union_of({})); }), "wall[1] (union)", "smallest extent 0 m"},
  };
  CHECK(bad_input::run<ps::config_error>(cases) == 18);
}

TEST_CASE("bad input: fluid and paper materials and Table 1") {
  const std::vector<bad_case> cases = {
      {"rest density zero", with_fluid([](auto& m) { m.rest_density = 0; }), "fluid[1].rest_density", "= 0 ", "[1, 100000]"},
      {"rest density NaN", with_fluid([](auto& m) { m.rest_density = qnan; }), "fluid[1].rest_density", "nan"},
      {"kinematic viscosity negative", with_fluid([](auto& m) { m.kinematic_viscosity = -1; }), "fluid[1].kinematic_viscosity", "-1"},
      {"elasticity 1e8", with_fluid([](auto& m) { m.elasticity = real(1e8); }), "fluid[1].elasticity", "100000000"},
      {"yield strain NaN", with_fluid([](auto& m) { m.yield_strain = qnan; }), "fluid[1].yield_strain", "nan"},
      {"elastic decay negative", with_fluid([](auto& m) { m.elastic_decay = -1; }), "fluid[1].elastic_decay", "-1"},
      {"diffusivity 2", with_fluid([](auto& m) { m.diffusivity = 2; }), "fluid[1].diffusivity", "= 2 ", "[0, 1]"},
      {"diffusivity weight negative", with_fluid([](auto& m) { m.diffusivity_weight = -1; }), "fluid[1].diffusivity_weight", "-1"},
      {"surface tension infinite", with_fluid([](auto& m) { m.surface_tension = pinf; }), "fluid[1].surface_tension", "inf"},
      {"dynamic viscosity zero", with_fluid([](auto& m) { m.dynamic_viscosity = 0; }), "fluid[1].dynamic_viscosity", "= 0 "},
      {"absorbable fraction 1.5", with_fluid([](auto& m) { m.absorbable_fraction = real(1.5); }), "fluid[1].absorbable_fraction", "1.5"},
      {"concentration negative", with_fluid([](auto& m) {
         m.concentrations = {real(0.5), real(-0.1)};
       }),
       "fluid[1].concentrations[1]", "-0.1"},
      {"first fluid bad", build_with([](builder& b) {
         ps::simulation_builder<> c;
         ps::fluid_material m;
         m.rest_density = -5;
         b = c.spacing(s).add_fluid(m, ps::shapes::box(vec3::Zero(), vec3(4 * s, 4 * s, 4 * s)));
       }),
       "fluid[0].rest_density", "-5"},
      {"Table 1 liquid with a negative viscosity", build_with([](builder& b) {
         ps::table1::liquid l = ps::table1::flower_binder;
         l.mu_v = -1;
         b.add_fluid(ps::table1::material(l, s), ps::shapes::box(vec3(0, 4 * s, 0), vec3(4 * s, 5 * s, 4 * s)));
       }),
       "fluid[1].dynamic_viscosity", "-1"},
      {"Table 1 liquid with a NaN surface tension", build_with([](builder& b) {
         ps::table1::liquid l = ps::table1::flower_solvent;
         l.gamma = qnan;
         b.add_fluid(ps::table1::material(l, s), ps::shapes::box(vec3(0, 4 * s, 0), vec3(4 * s, 5 * s, 4 * s)));
       }),
       "fluid[1].surface_tension", "nan"},
      {"capillary radius negative", with_paper([](auto& m) { m.capillary_radius = -1; }), "paper[0].capillary_radius", "-1", "[0, 0.001]"},
      {"slip 1 m", with_paper([](auto& m) { m.slip = 1; }), "paper[0].slip", "= 1 "},
      {"contact angle 2 rad", with_paper([](auto& m) { m.contact_angle = 2; }), "paper[0].contact_angle", "= 2 "},
      {"thickness zero", with_paper([](auto& m) { m.thickness = 0; }), "paper[0].thickness", "= 0 "},
      {"porosity zero", with_paper([](auto& m) { m.porosity = 0; }), "paper[0].porosity", "= 0 "},
      {"absorbency cell zero", with_paper([](auto& m) { m.absorbency_cell = 0; }), "paper[0].absorbency_cell", "= 0 "},
      {"absorbency without columns", with_paper([](auto& m) {
         m.absorbency = {1, 1};
       }),
       "paper[0].absorbency_columns", "= 0 "},
      {"absorbency not a multiple of columns", with_paper([](auto& m) {
         m.absorbency = {1, 1, 1};
         m.absorbency_columns = 2;
       }),
       "paper[0].absorbency", "3 values", "absorbency_columns = 2"},
      {"absorbency value 11", with_paper([](auto& m) {
         m.absorbency = {1, 11};
         m.absorbency_columns = 2;
       }),
       "paper[0].absorbency[1]", "11", "[0, 10]"},
      {"height value 2 mm", with_paper([](auto& m) {
         m.height = {0, real(2e-3)};
         m.height_columns = 2;
       }),
       "paper[0].height[1]", "0.002", "[-0.001, 0.001]"},
      {"height without columns", with_paper([](auto& m) {
         m.height = {0, 0};
       }),
       "paper[0].height_columns", "= 0 "},
      {"paper sheet thinner than the spacing",
       build_with([](builder& b) { b.add_paper({}, ps::shapes::box(vec3(0, -s, 0), vec3(s, real(-0.005), s))); }), "paper[0].shape (box)",
       "smallest extent"},
      {"paper map cell zero",
       [] {
         ps::absorption::paper_map_spec sp;
         sp.columns = sp.rows = 4;
         sp.cell = 0;
         (void)ps::absorption::paper_map(sp, 1);
       },
       "paper_map_spec.cell", "= 0 "},
      {"paper map without columns", [] { (void)ps::absorption::paper_map(ps::absorption::paper_map_spec{}, 1); }, "paper_map_spec.columns",
       "= 0 ", "[1, 16384]"},
      {"paper map of 20000 rows",
       [] {
         ps::absorption::paper_map_spec sp;
         sp.columns = 4;
         sp.rows = 20000;
         (void)ps::absorption::paper_map(sp, 1);
       },
       "paper_map_spec.rows", "20000"},
      {"paper map at NaN",
       [] {
         ps::absorption::paper_map_spec sp;
         sp.columns = sp.rows = 4;
         sp.origin.x() = qnan;
         (void)ps::absorption::paper_map(sp, 1);
       },
       "paper_map_spec.origin", "nan"},
      {"paper map covering with cell zero", [] { (void)ps::absorption::paper_map_spec::covering(vec3::Zero(), vec3(1, 0, 1), 0, 0); },
       "paper_map_spec.cell", "= 0 "},
      {"paper map covering 20000 cells",
       [] { (void)ps::absorption::paper_map_spec::covering(vec3::Zero(), vec3(20, 0, 1), real(1e-3), 0); }, "paper_map_spec.columns",
       "20000 cells of 0.001 m", "at most 16384 cells per axis"},
      {"paper map of 1e12 pigments",
       [] {
         ps::absorption::paper_map_spec sp;
         sp.columns = sp.rows = 16384;
         (void)ps::absorption::paper_map(sp, std::size_t{1000000000000});
       },
       "paper_map.pigments", "1000000000000", "[0, 64]"},
  };
  CHECK(bad_input::run<ps::config_error>(cases) >= 30);
}

TEST_CASE("bad input: policy settings") {
  // Through the builder with every optional policy slot filled (build() validates each slot's settings) ...
  using full =
      ps::policies<ps::neighbor::uniform_grid, ps::pressure::pcisph, ps::viscosity::explicit_laplacian, ps::elasticity::von_mises,
                   ps::diffusion::curvature_fick, ps::absorption::lucas_washburn, ps::kernels::cubic_spline, ps::surface_tension::akinci>;
  using full_builder = ps::simulation_builder<full>;
  auto pressure = [](auto edit) {
    return build_with<full>([edit](full_builder& b) {
      ps::pressure::pcisph::settings_type st;
      edit(st);
      b.pressure(st);
    });
  };
  auto viscosity = [](auto edit) {
    return build_with<full>([edit](full_builder& b) {
      ps::viscosity::explicit_laplacian::settings_type st;
      edit(st);
      b.viscosity(st);
    });
  };
  auto elasticity = [](auto edit) {
    return build_with<full>([edit](full_builder& b) {
      ps::elasticity::von_mises::settings_type st;
      edit(st);
      b.elasticity(st);
    });
  };
  auto diffusion = [](auto edit) {
    return build_with<full>([edit](full_builder& b) {
      ps::diffusion::curvature_fick::settings_type st;
      edit(st);
      b.diffusion(st);
    });
  };
  auto absorption = [](auto edit) {
    return build_with<full>([edit](full_builder& b) {
      ps::absorption::lucas_washburn::settings_type st;
      edit(st);
      b.absorption(st);
    });
  };
  auto tension = [](auto edit) {
    return build_with<full>([edit](full_builder& b) {
      ps::surface_tension::akinci::settings_type st;
      edit(st);
      b.surface_tension(st);
    });
  };
  // ... and the other policies' settings through validate(), which build() calls the same way.
  auto direct = [](auto st, auto edit) {
    return [st, edit]() mutable {
      edit(st);
      st.validate();
    };
  };
  const std::vector<bad_case> cases = {
      {"pcisph tolerance zero", pressure([](auto& st) { st.tolerance = 0; }), "pcisph.tolerance", "= 0 "},
      {"pcisph max_iterations zero", pressure([](auto& st) { st.max_iterations = 0; }), "pcisph.max_iterations", "= 0 "},
      {"pcisph relaxation 2", pressure([](auto& st) { st.relaxation = 2; }), "pcisph.relaxation", "= 2 "},
      {"pcisph min_iterations above max", pressure([](auto& st) { st.min_iterations = st.max_iterations + 1; }), "pcisph.min_iterations",
       "is invalid"},
      {"viscosity wall friction negative", viscosity([](auto& st) { st.wall_friction = -1; }), "viscosity.wall_friction", "-1"},
      {"viscosity dt factor NaN", viscosity([](auto& st) { st.dt_factor = qnan; }), "viscosity.dt_factor", "nan"},
      {"elasticity min_correction_det zero", elasticity([](auto& st) { st.min_correction_det = 0; }), "elasticity.min_correction_det",
       "= 0 "},
      {"elasticity artificial stress 2", elasticity([](auto& st) { st.artificial_stress = 2; }), "elasticity.artificial_stress", "= 2 "},
      {"curvature diffusion max_diffusivity zero", diffusion([](auto& st) { st.max_diffusivity = 0; }), "diffusion.max_diffusivity",
       "= 0 "},
      {"curvature diffusion gradient floor NaN", diffusion([](auto& st) { st.gradient_floor = qnan; }), "diffusion.gradient_floor", "nan"},
      {"absorption initial penetration zero", absorption([](auto& st) { st.initial_penetration = 0; }), "absorption.initial_penetration",
       "= 0 "},
      {"absorption contact distance 10", absorption([](auto& st) { st.contact_distance = 10; }), "absorption.contact_distance", "10"},
      {"absorption wicking cycles zero", absorption([](auto& st) { st.max_wicking_cycles = 0; }), "absorption.max_wicking_cycles", "= 0 "},
      {"absorption map cell negative", absorption([](auto& st) { st.map_cell = -1; }), "absorption.map_cell", "-1"},
      {"absorption map cell below the paper map's smallest", absorption([](auto& st) { st.map_cell = real(1e-9); }), "absorption.map_cell",
       "1e-09", "[1e-07, 1]"},
      {"surface tension calibration zero", tension([](auto& st) { st.calibration = 0; }), "surface_tension.calibration", "= 0 "},
      {"surface tension cohesion negative", tension([](auto& st) { st.cohesion_weight = -1; }), "surface_tension.cohesion_weight", "-1"},
      {"wcsph speed of sound zero", direct(ps::pressure::wcsph::settings_type{}, [](auto& st) { st.speed_of_sound = 0; }),
       "wcsph.speed_of_sound", "= 0 "},
      {"wcsph exponent 0.5", direct(ps::pressure::wcsph::settings_type{}, [](auto& st) { st.exponent = real(0.5); }), "wcsph.exponent",
       "0.5"},
      {"clavet relaxation iterations zero", direct(ps::pressure::clavet_relaxation::settings_type{}, [](auto& st) { st.iterations = 0; }),
       "clavet_relaxation.iterations", "= 0 "},
      {"clavet relaxation stiffness negative",
       direct(ps::pressure::clavet_relaxation::settings_type{}, [](auto& st) { st.stiffness = -1; }), "clavet_relaxation.stiffness", "-1"},
      {"dfsph tolerance 0.9", direct(ps::pressure::dfsph::settings_type{}, [](auto& st) { st.tolerance = real(0.9); }), "dfsph.tolerance",
       "0.9"},
      {"dfsph relaxation zero", direct(ps::pressure::dfsph::settings_type{}, [](auto& st) { st.relaxation = 0; }), "dfsph.relaxation",
       "= 0 "},
      {"implicit viscosity tolerance zero", direct(ps::viscosity::implicit::settings_type{}, [](auto& st) { st.tolerance = 0; }),
       "viscosity.tolerance", "= 0 "},
      {"clavet impulses sigma negative", direct(ps::viscosity::clavet_impulses::settings_type{}, [](auto& st) { st.sigma = -1; }),
       "clavet_impulses.sigma", "-1"},
      {"clavet springs stiffness NaN", direct(ps::elasticity::clavet_springs::settings_type{}, [](auto& st) { st.stiffness = qnan; }),
       "clavet_springs.stiffness", "nan"},
      {"fick dt factor 1", direct(ps::diffusion::fick::settings_type{}, [](auto& st) { st.dt_factor = 1; }), "diffusion.dt_factor", "= 1 "},
  };
  CHECK(bad_input::run<ps::config_error>(cases) >= 25);
  CHECK(good_scene<full>().build().particles().size() > 0);
}

TEST_CASE("bad input: scene descriptions") {
  auto check = [](auto scene, auto edit) {
    return [scene, edit]() mutable {
      edit(scene);
      scene.validate();
    };
  };
  ps::scenes::painting_view view;
  view.grid.columns = view.grid.rows = 4;
  view.support = real(0.02);
  const std::vector<bad_case> cases = {
      {"flower spacing zero", check(ps::scenes::flower{}, [](auto& f) { f.spacing = 0; }), "flower.spacing", "= 0 ", "[1e-05, 0.01]"},
      {"flower size NaN", check(ps::scenes::flower{}, [](auto& f) { f.size = qnan; }), "flower.size", "nan"},
      {"logo spacing 1 m", check(ps::scenes::logo_into_solvent{}, [](auto& l) { l.spacing = 1; }), "logo.spacing", "= 1 "},
      {"logo mask threshold 1", check(ps::scenes::logo_into_solvent{}, [](auto& l) { l.mask_threshold = 1; }), "logo.mask_threshold",
       "= 1 "},
      {"pollock spacing NaN", check(ps::scenes::pollock{}, [](auto& p) { p.spacing = qnan; }), "pollock.spacing", "nan"},
      {"pollock canvas too narrow", check(ps::scenes::pollock{}, [](auto& p) { p.canvas_width = 0; }), "pollock.canvas_width", "= 0 "},
      {"blobs radius zero", check(ps::scenes::viscoelastic_blobs{}, [](auto& b) { b.radius = 0; }), "viscoelastic_blobs.radius", "= 0 "},
      {"blobs spacing infinite", check(ps::scenes::viscoelastic_blobs{}, [](auto& b) { b.spacing = pinf; }), "viscoelastic_blobs.spacing",
       "inf"},
      {"painting view support zero", check(view, [](auto& v) { v.support = 0; }), "painting_view.support", "= 0 "},
      {"painting view max height NaN", check(view, [](auto& v) { v.max_height = qnan; }), "painting_view.max_height", "nan"},
      {"painting view without a grid", check(view, [](auto& v) { v.grid.columns = 0; }), "paper_map_spec.columns", "= 0 "},
  };
  CHECK(bad_input::run<ps::config_error>(cases) == 11);
}
