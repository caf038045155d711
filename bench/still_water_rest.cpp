// Still water at rest (issue 9 §3): cases/still-water-tank.json (1 m x 0.5 m, dx = 0.02 m,
// every option at its default) held for `end` seconds, with the options a user may change.
// Every `every` seconds it prints, over the fluid and that window:
//   - max |v| / sqrt(g H) and the kinetic energy per unit mass over g H (growth or decay);
//   - the largest pressure error against the exact Tait hydrostatic profile
//     (core/scene/hydrostatic.hpp), as a fraction of rho0 g (H - y), for particles more than
//     3 h below the surface, with H the initial surface;
//   - the floor pressure error: the mean over the bottom fluid row against the profile, as a
//     fraction of rho0 g (H - y).
// The bound of the issue: 1e-3 sqrt(g H) and 1 %.
//   bench_still_water_rest [key=value ...]
//     end=60 every=1 ddt=none|fourtakas|molteni delta=0.1 alpha=<0.01> beta=0
//     walls=adami|adami_lj|zero_lj lj_r0=1 (LJ cutoff in spacings) settle=<auto> tau=0.1 h=<1.21> dt=<fixed 1e-4 s>|cfl
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "core/scene/hydrostatic.hpp"
#include "core/sim/simulation.hpp"
#include "tests/validation/case_files.hpp"

using namespace liqsph;

int main(int argc, char** argv) {
  std::map<std::string, std::string> opt;
  for (int a = 1; a < argc; ++a) {
    const std::string s = argv[a];
    const auto eq = s.find('=');
    if (eq == std::string::npos) {
      std::fprintf(stderr, "argument '%s' is not key=value (see the comment at the top of bench/still_water_rest.cpp)\n", argv[a]);
      return 2;
    }
    opt[s.substr(0, eq)] = s.substr(eq + 1);
  }
  auto num = [&](const char* k, double dflt) { return opt.count(k) ? std::atof(opt[k].c_str()) : dflt; };
  auto str = [&](const char* k, const char* dflt) { return opt.count(k) ? opt[k] : std::string(dflt); };

  CaseSpec spec = testing::load_case("still-water-tank.json");
  spec.end_time = num("end", 60.0);
  const double every = num("every", 1.0);
  const std::string ddt = str("ddt", "none"), walls = str("walls", "adami"), dt = str("dt", "");
  if (ddt != "none") {
    spec.density_diffusion = DensityDiffusionSpec{};
    spec.density_diffusion->form = ddt == "molteni" ? DensityDiffusionForm::Molteni : DensityDiffusionForm::Fourtakas;
    spec.density_diffusion->delta = num("delta", 0.1);
  }
  // the case's defaults (artificial viscosity alpha = 0.01, auto settling, the kernel's
  // smoothing ratio) unless an option replaces them; alpha=0 and settle=0 turn them off
  if (opt.count("alpha")) {
    if (num("alpha", 0) > 0) spec.artificial_viscosity = ArtificialViscositySpec{num("alpha", 0), num("beta", 0), 0.1};
    else spec.artificial_viscosity.reset();
  }
  if (opt.count("settle") && opt["settle"] != "auto") {
    if (num("settle", 0) > 0) spec.initial_settling = SettlingSpec{num("settle", 0), num("tau", 0.1)};
    else spec.initial_settling.reset();
  }
  if (opt.count("h")) spec.smoothing_ratio = num("h", 1.21);
  if (dt == "cfl") spec.time_step.adaptive = true;
  else if (!dt.empty()) spec.time_step.fixed_dt = std::atof(dt.c_str());
  if (walls != "adami") {  // Monaghan 1994's D = 5 g H, r0 = dx, as the thesis's cases
    spec.walls.lennard_jones = LennardJonesSpec{5 * 9.81 * 0.5, num("lj_r0", 1.0) * spec.spacing, 12, 6};
    spec.walls.treatment = walls == "adami_lj" ? WallTreatmentKind::Adami : WallTreatmentKind::ZeroPressure;
  }
  spec.output.snapshot_times.clear();
  spec.probes.clear();
  const double H = 0.5, g = 9.81, scale = std::sqrt(g * H);
  const MaterialSpec& mat = spec.materials[0];
  const double B = mat.density * mat.sound_speed * mat.sound_speed / mat.gamma;
  const auto t0 = std::chrono::steady_clock::now();
  Simulation<2> sim(spec);
  const double deep = H - 3 * sim.smoothing_length(), floor_row = 1.5 * spec.spacing;
  double next = every, v_max = 0, p_err = 0, v_all = 0, p_all = 0, floor_err = 0;
  while (sim.time() < spec.end_time - 1e-12) {
    if (auto stop = sim.step()) {
      std::printf("stopped at t = %.3f s: %s\n", sim.time(), stop->message.c_str());
      return 1;
    }
    if (sim.steps() % 10 == 0 || sim.time() >= next - 1e-9) {
      const auto& P = sim.particles();
      for (auto i : sim.fluid_slots()) {
        v_max = std::max(v_max, P.v[i].norm() / scale);
        const double y = P.x[i][1];
        if (y < deep) {
          const double ref = tait_hydrostatic_pressure(mat.density, B, mat.gamma, g, H - y);
          p_err = std::max(p_err, std::abs(P.p[i] - ref) / (mat.density * g * (H - y)));
        }
      }
    }
    if (sim.time() >= next - 1e-9) {
      const auto& P = sim.particles();
      double ke = 0, fsum = 0;
      int fn = 0;
      for (auto i : sim.fluid_slots()) {
        ke += 0.5 * P.v[i].squaredNorm();
        const double y = P.x[i][1];
        if (y < floor_row) {
          fsum += (P.p[i] - tait_hydrostatic_pressure(mat.density, B, mat.gamma, g, H - y)) / (mat.density * g * (H - y));
          ++fn;
        }
      }
      ke /= sim.fluid_slots().size() * g * H;
      floor_err = fn ? fsum / fn : 0.0;
      std::printf("t=%6.2f  max|v|/sqrt(gH)=%.2e  ke/(gH)=%.2e  max|p-p_h|/(rho0 g (H-y))=%.2e  floor=%+.2e\n",
                  sim.time(), v_max, ke, p_err, floor_err);
      std::fflush(stdout);
      v_all = std::max(v_all, v_max), p_all = std::max(p_all, p_err);
      v_max = p_err = 0;
      next += every;
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("settling: %s\n", sim.settling_summary().c_str());
  std::printf("RESULT h/dx=%g settle=%g walls=%s ddt=%s alpha=%g end=%g max|v|/sqrt(gH)=%.2e max_p_err=%.2e floor=%+.2e steps=%ld particles=%zu wall=%.1fs\n",
              spec.smoothing_ratio, spec.initial_settling ? spec.initial_settling->duration : 0.0, walls.c_str(), ddt.c_str(),
              spec.artificial_viscosity ? spec.artificial_viscosity->alpha : 0.0, spec.end_time, v_all, p_all,
              floor_err, sim.steps(), sim.fluid_slots().size(), wall);
  return 0;
}
