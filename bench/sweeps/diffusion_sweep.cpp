// Accuracy against cost of pigment diffusion: a Gaussian (sigma0 = 3 cm, D = 1e-4 m^2/s) spread until its
// variance doubles (t = 4.5 s), at several particle spacings, for diffusion::fick and diffusion::curvature_fick.
//
// Error: relative L2 error of the concentration at the particles, sqrt(sum V (c - c_ref)^2 / sum V c_ref^2).
// fick: c_ref = the exact Gaussian. curvature_fick (Eq. 8 has no closed-form solution): c_ref = the run at the
// finest spacing (0.006 m) on the same layout, Shepard-interpolated to the particle (self-convergence).
// Cost: wall time of the apply() calls (10 flow steps of 0.45 s, sub-cycled inside).
//
// Output CSV on stdout: method,layout,parameter,ms_per_step,error,N,threads,total_ms,subcycles,ms_per_simulated_second
//   (ms_per_step: wall ms per flow step; ms_per_simulated_second: total_ms / t_end)
//   parameter = particle spacing in m. Usage: diffusion_sweep [--quick] [--out FILE.csv] (without --out the CSV goes
//   to stdout: diffusion_sweep > docs/images/diffusion_convergence.csv).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <vector>

#include <fmt/format.h>
#include <tbb/info.h>

#include "../common/gaussian_diffusion.hpp"
#include "paintsph/diffusion/curvature_fick.hpp"
#include "paintsph/diffusion/fick.hpp"

using paintsph_test::diffusion_cloud;
namespace ps = paintsph;
using ps::real;

namespace {

// The case (cube, Gaussian, exact solution, cloud, timed run, L2 error) is shared with resolution_sweep.
using namespace paintsph_bench::gaussian;
using result = run_result;

// Shepard interpolation of the reference cloud's field at x.
double sample(const diffusion_cloud& ref, const ps::vec3& x) {
  double num = 0, den = 0;
  ref.fluid_search.for_each_near(x, ref.kernel.support(), [&](std::uint32_t j) {
    const double w =
        static_cast<double>(ref.fluid.masses()[j] / ref.fluid.densities()[j] * ref.kernel.value((x - ref.fluid.positions()[j]).norm()));
    num += w * static_cast<double>(ref.fluid.concentration(j)[0]);
    den += w;
  });
  return den > 0 ? num / den : 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::FILE* out = stdout;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--quick") == 0) {
      quick = true;
    } else if (std::strcmp(argv[a], "--out") == 0 && a + 1 < argc) {
      const std::filesystem::path path = argv[++a];
      if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
      out = std::fopen(path.string().c_str(), "w");
      if (out == nullptr) {
        fmt::print(stderr, "diffusion_sweep: cannot write {}\n", path.string());
        return 1;
      }
    } else {
      fmt::print(stderr, "usage: diffusion_sweep [--quick] [--out FILE.csv]\n");
      return 2;
    }
  }
  const int threads = tbb::info::default_concurrency();
  std::vector<double> spacings = {0.03, 0.024, 0.02, 0.015, 0.012, 0.01, 0.0075};
  double ref_spacing = 0.006;
  if (quick) {
    spacings = {0.03, 0.02, 0.015};
    ref_spacing = 0.01;
  }
  const real jitter = real(0.25);
  auto curvature_policy = [] {
    ps::diffusion::curvature_fick c;
    c.settings.max_diffusivity = real(2e-4);
    return c;
  };

  // References for curvature_fick, one per layout.
  std::unique_ptr<diffusion_cloud> refs[2];
  for (int l = 0; l < 2; ++l) {
    refs[l] = make_cloud(ref_spacing, l == 1 ? jitter : real(0));
    auto c = curvature_policy();
    const result r = run(c, *refs[l]);
    fmt::print(stderr, "curvature_fick reference ({}) at spacing {} m: {} particles, {:.0f} ms\n", l == 1 ? "jittered" : "lattice",
               ref_spacing, refs[l]->fluid.size(), r.total_ms);
  }

  fmt::print(out, "method,layout,parameter,ms_per_step,error,N,threads,total_ms,subcycles,ms_per_simulated_second\n");
  for (const double sp : spacings) {
    for (const real jit : {real(0), jitter}) {
      const char* layout = jit > 0 ? "jittered" : "lattice";
      {
        auto cl = make_cloud(sp, jit);
        ps::diffusion::fick f;
        const result r = run(f, *cl);
        fmt::print(out, "fick,{},{},{:.4f},{:.6e},{},{},{:.3f},{},{:.3f}\n", layout, sp, r.total_ms / steps, l2_error(*cl, exact),
                   cl->fluid.size(), threads, r.total_ms, r.subcycles, r.total_ms / t_end);
      }
      {
        const diffusion_cloud& ref = *refs[jit > 0 ? 1 : 0];
        auto cl = make_cloud(sp, jit);
        auto c = curvature_policy();
        const result r = run(c, *cl);
        fmt::print(out, "curvature_fick,{},{},{:.4f},{:.6e},{},{},{:.3f},{},{:.3f}\n", layout, sp, r.total_ms / steps,
                   l2_error(*cl, [&](const ps::vec3& x) { return sample(ref, x); }), cl->fluid.size(), threads, r.total_ms, r.subcycles,
                   r.total_ms / t_end);
      }
      std::fflush(out);
    }
  }
  if (out != stdout) std::fclose(out);
  return 0;
}
