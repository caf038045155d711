// Error against wall time for the Poiseuille case (cases/poiseuille.json) at several
// resolutions: n particles across the channel (40 = Table 3.1), dt scaled with the
// viscous condition (dt ~ dx^2), errors against the Morris series at t = 1 s.
//   bench_poiseuille_convergence [n ...]
//   bench_poiseuille_convergence variants   (n = 40: what each wall/Morris setting costs)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/sim/simulation.hpp"
#include "core/studies/analytic_references.hpp"
#include "tests/validation/case_files.hpp"

using namespace liqsph;

struct Errors {
  double linf, l2;  // %, L_inf relative to the steady peak, L2 relative to the reference RMS
};

Errors errors_against_series(const Simulation<2>& sim, double F, double nu, double L) {
  double linf = 0, e2 = 0, r2 = 0;
  for (auto i : sim.fluid_slots()) {
    const double ref = reference::poiseuille_velocity(sim.particles().x[i][1], sim.time(), F, nu, L);
    const double e = sim.particles().v[i][0] - ref;
    linf = std::max(linf, std::abs(e));
    e2 += e * e;
    r2 += ref * ref;
  }
  return {100 * linf / (F * L * L / (8 * nu)), 100 * std::sqrt(e2 / r2)};
}

struct Variant {
  const char* name;
  NoSlip no_slip;
  double eta_factor, beta_max;
};

int run_variants() {
  const Variant variants[] = {
      {"zero-velocity walls (thesis), eta 0.1 h", NoSlip::ZeroVelocity, 0.1, 1.5},
      {"Morris walls, eta 0.1 h, beta_max 1.5 (Morris 1997)", NoSlip::MorrisExtrapolation, 0.1, 1.5},
      {"Morris walls, eta 0.1 h, beta_max 5", NoSlip::MorrisExtrapolation, 0.1, 5},
      {"Morris walls, eta 0.01 h, beta_max 1.5", NoSlip::MorrisExtrapolation, 0.01, 1.5},
      {"Morris walls, eta 0.01 h, beta_max 5 (shipped case)", NoSlip::MorrisExtrapolation, 0.01, 5},
  };
  std::printf("%-55s %10s %10s %10s\n", "variant (n = 40, t = 1 s)", "L_inf (%)", "L2 (%)", "wall (s)");
  for (const auto& v : variants) {
    CaseSpec spec = testing::load_case("poiseuille.json");
    spec.walls.no_slip = v.no_slip;
    spec.viscosity_eta_factor = v.eta_factor;
    spec.walls.morris_beta_max = v.beta_max;
    const double F = spec.gravity[0], L = 1e-3;
    const double nu = spec.materials[0].dynamic_viscosity / spec.materials[0].density;
    const auto t0 = std::chrono::steady_clock::now();
    Simulation<2> sim(spec);
    while (sim.time() < 1.0 - 0.5 * spec.time_step.fixed_dt) sim.step();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const Errors e = errors_against_series(sim, F, nu, L);
    std::printf("%-55s %10.4f %10.4f %10.2f\n", v.name, e.linf, e.l2, wall);
  }
  return 0;
}

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "variants") return run_variants();
  std::vector<int> sizes;
  for (int k = 1; k < argc; ++k) sizes.push_back(std::atoi(argv[k]));
  if (sizes.empty()) sizes = {20, 40, 80};
  std::printf("%6s %9s %10s %10s %10s %10s\n", "n", "particles", "dt (s)", "L_inf (%)", "L2 (%)", "wall (s)");
  for (int n : sizes) {
    CaseSpec spec = testing::load_case("poiseuille.json");
    const double s = 40.0 / n, L = 1e-3;
    spec.spacing *= s;
    spec.time_step.fixed_dt *= s * s;
    for (auto& b : spec.bodies)
      if (auto* box = std::get_if<BoxShape>(&b.shape); box && b.kind == BodyKind::Wall) {
        // keep 4 rows of wall particles at every resolution
        if (box->max[1] <= 0) box->min[1] = -4 * spec.spacing;
        else box->max[1] = L + 4 * spec.spacing;
      }
    spec.domain_min[1] = -5 * spec.spacing;
    spec.domain_max[1] = L + 5 * spec.spacing;
    const double F = spec.gravity[0], nu = spec.materials[0].dynamic_viscosity / spec.materials[0].density;
    const auto t0 = std::chrono::steady_clock::now();
    Simulation<2> sim(spec);
    while (sim.time() < 1.0 - 0.5 * spec.time_step.fixed_dt)
      if (auto stop = sim.step()) { std::printf("n = %d stopped: %s\n", n, stop->message.c_str()); return 1; }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const Errors e = errors_against_series(sim, F, nu, L);
    std::printf("%6d %9zu %10.2e %10.4f %10.4f %10.2f\n", n, sim.fluid_count(), spec.time_step.fixed_dt,
                e.linf, e.l2, wall);
  }
}
