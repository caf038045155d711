// Plane Bingham Poiseuille (cases/bingham-poiseuille.json) at three Bingham numbers (plug
// half-width s0 = tau_y / (rho F) at 30, 60, 80 % of the half-width L) and several
// resolutions: the error of the steady profile and of the plug speed against
// analytic::bingham_poiseuille_velocity, and how rigid the plug is, for
//   explicit: bilinear cap 100 mu_B, adaptive dt (viscous bound 0.125 h^2 rho / mu_max)
//   implicit: bilinear cap 1e5 mu_B, CFL/force dt (numerics.viscosity_solver implicit)
//   bench_bingham_plug [end_time [solvers [max_n]]]   end_time default 1.5 s (steady by
//   then); solvers "both" (default), "implicit" or "explicit"; explicit runs stop at n = 20;
//   max_n (80); the implicit cap in mu_B (1e5); dt_max (0.01 s); plug fractions in tenths ("368")
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/sim/simulation.hpp"
#include "core/studies/analytic_references.hpp"
#include "tests/validation/bingham_scene.hpp"

using namespace liqsph;

int main(int argc, char** argv) {
  const double end = argc > 1 ? std::atof(argv[1]) : 1.5;
  const std::string which = argc > 2 ? argv[2] : "both";
  const int max_n = argc > 3 ? std::atoi(argv[3]) : 80;  // up to 160
  const double implicit_cap = argc > 4 ? std::atof(argv[4]) : 1e5;
  const double dt_max = argc > 5 ? std::atof(argv[5]) : 0.01;
  const char* fracs = argc > 6 ? argv[6] : "368";
  std::printf("%-9s %5s %4s %9s %10s %10s %10s %8s %9s %9s %8s\n", "solver", "plug", "n", "cap/muB", "dt (s)",
              "Linf (%)", "plug (%)", "rigid(%)", "steps", "CG/solve", "wall(s)");
  for (const char* f = fracs; *f; ++f) {
    const double frac = (*f - '0') / 10.0;
    for (int n : {10, 20, 40, 80, 160}) {
      for (bool implicit : {false, true}) {
        if (!implicit && n > 20) continue;  // explicit at cap 100: 1.2M steps at n = 40
        if (n > max_n || (which != "both" && which != (implicit ? "implicit" : "explicit"))) continue;
        const double cap = implicit ? implicit_cap : 100;
        CaseSpec spec = testing::bingham_channel(n, frac, cap, implicit);
        spec.time_step.dt_max = dt_max;
        Simulation<2> sim(spec);
        const auto t0 = std::chrono::steady_clock::now();
        bool stopped = false;
        while (sim.time() < end * (1 - 1e-12) && !stopped) {
          sim.clamp_next_dt(end - sim.time());
          stopped = sim.step().has_value();
        }
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const testing::PlugErrors e = testing::plug_errors(sim, spec);
        const auto st = sim.implicit_viscosity_stats();
        std::printf("%-9s %4.0f%% %4d %9.0e %10.2e %10.3f %10.3f %8.4f %9ld %9.1f %8.2f%s\n",
                    implicit ? "implicit" : "explicit", 100 * frac, n, cap, sim.last_dt(), 100 * e.linf,
                    100 * e.plug, 100 * e.rigidity, sim.steps(), st.solves ? double(st.iterations) / st.solves : 0.0,
                    wall, stopped ? "  STOPPED" : "");
        std::fflush(stdout);
      }
    }
  }
  return 0;
}
