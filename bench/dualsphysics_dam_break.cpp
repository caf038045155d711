// liqsph against DualSPHysics on DualSPHysics's own 2D dam break (issue 15).
//
// The scene: a 0.2 m x 0.2 m water column at the left of a 0.8 m x 0.4 m tank, as in the
// side-by-side measurement the issue reports, with liqsph set as close to DualSPHysics's
// defaults for that case as its options allow:
//   - Wendland C2 kernel at h = sqrt(2) dp (DualSPHysics's 2D h = coefh sqrt(2) dp with
//     coefh = 1), so a support of 2h = 2.83 dp;
//   - adaptive step, CFL 0.2 on dt <= CFL h / (c0 + |v|max);
//   - Monaghan artificial viscosity alpha = 0.02, beta = 0, phi = 0.1 h (DualSPHysics's
//     eta^2 = 0.01 h^2);
//   - no laminar viscosity (DualSPHysics's ViscoTreatment 1: artificial only);
//   - c0 = 20 sqrt(g H) = 28.0 m/s (DualSPHysics's coefsound = 20 on the column height);
//   - 3 layers of wall particles with the pressure extrapolated from the fluid (Adami et
//     al. 2012), where DualSPHysics uses its dynamic boundary: both put the wall force
//     into the pressure term, and the issue measured both fronts within 1-2 %.
//
// For each spacing the program writes the case in the project's format (so that
// `liqsph run <file>` repeats it), runs it to its end time with 1 and 2 threads, and reports
// wall time, steps, particle-steps/s, the mean neighbour count, the surge front (largest
// fluid x + dp/2, as the surge_front probe), the memory (the simulation's state bytes per
// particle and the process's peak RSS) and where the time went (the module clocks).
//
// Where an operator supplies a DualSPHysics CPU binary and the particle file GenCase made
// for the same case (the path without extension), each liqsph run is followed by a
// DualSPHysics run with the same thread count (A B A B, as the issue measured), timed the
// same way. DualSPHysics is never vendored or downloaded here.
//
//   bench_dualsphysics_dam_break [--dp 0.005,0.001] [--end 0.1] [--threads 1,2]
//       [--repeats 1] [--out bench-out] [--pair-loop auto|scalar] [--skin S]
//       [--dsph-bin PATH --dsph-case PATH [--dsph-args "..."]]
// Defaults: dp 0.005 to 2 s and 0.001 to 0.1 s (the table); --end overrides.
// --skin sets numerics.pair_list_skin (the case's default when absent).
#include <omp.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "api/case_parser.hpp"
#include "core/sim/openmp_runtime.hpp"
#include "core/sim/simulation.hpp"

using namespace liqsph;
namespace fs = std::filesystem;

namespace {

constexpr double kColumn = 0.2, kTankLength = 0.8, kTankHeight = 0.4, kGravity = 9.81;

nlohmann::ordered_json dam_break_case(double dp, double end_time, bool ddt, const std::string& pair_loop, double skin) {
  using J = nlohmann::ordered_json;
  const double c0 = 20.0 * std::sqrt(kGravity * kColumn);
  const double margin = 6 * dp;  // room for the 3 wall layers outside the tank
  J c;
  c["name"] = "dualsphysics-dam-break";
  c["description"] =
      "DualSPHysics's 2D dam break for the performance comparison of issue 15 (bench/dualsphysics_dam_break.cpp): "
      "a 0.2 m x 0.2 m column in a 0.8 m x 0.4 m tank, Wendland C2 at h = sqrt(2) dp, CFL 0.2, artificial "
      "viscosity 0.02, c0 = 20 sqrt(g H), 3 wall layers with extrapolated pressure.";
  c["dimension"] = 2;
  c["spacing"] = dp;
  c["domain"] = {{"min", {-margin, -margin}}, {"max", {kTankLength + margin, kTankHeight + margin}}};
  c["materials"] = {{"water", {{"density", 1000}, {"sound_speed", c0}, {"kinematic_viscosity", 0.0}}}};
  c["bodies"] = J::array(
      {{{"name", "column"}, {"kind", "fluid"}, {"material", "water"},
        {"box", {{"min", {0, 0}}, {"max", {kColumn, kColumn}}}}},
       {{"name", "tank"}, {"kind", "wall"},
        {"polyline", {{"points", {{0, kTankHeight}, {0, 0}, {kTankLength, 0}, {kTankLength, kTankHeight}}}}},
        {"layers", 3}}});
  c["physics"] = {{"gravity", {0, -kGravity}},
                  {"density", "continuity"},
                  {"artificial_viscosity", {{"alpha", 0.02}, {"beta", 0.0}, {"phi_factor", 0.1}}},
                  {"walls", {{"treatment", "adami"}}}};
  if (ddt) c["physics"]["density_diffusion"] = {{"form", "fourtakas"}, {"delta", 0.1}};
  c["numerics"] = {{"initial_settling", "off"},
                   {"kernel", "wendland_c2"},
                   {"smoothing_ratio", std::sqrt(2.0)},
                   {"time_step", {{"mode", "adaptive"}, {"cfl", 0.2}}},
                   {"pair_loop", pair_loop},
                   {"end_time", end_time}};
  if (skin >= 0) c["numerics"]["pair_list_skin"] = skin;
  c["probes"] = J::array({{{"name", "front"}, {"type", "surge_front"}}});
  c["output"] = {{"snapshot_times", J::array()}, {"probe_interval", end_time / 20}};
  return c;
}

// A number > 0, read whole ("abc", "0" and "5s" are refused: std::atof took them as 0)
bool positive_number(const std::string& text, double& out) {
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end);
  return !text.empty() && end == text.c_str() + text.size() && std::isfinite(out) && out > 0;
}

// A comma-separated list of such numbers; false when an item is not one
bool parse_list(const std::string& s, std::vector<double>& out) {
  out.clear();
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) {
    double v = 0;
    if (!positive_number(item, v)) return false;
    out.push_back(v);
  }
  return !out.empty();
}

constexpr const char* kUsage =
    "usage: bench_dualsphysics_dam_break [--dp 0.005,0.001] [--end 0.1] [--threads 1,2] [--repeats 1]\n"
    "           [--out bench-out] [--ddt on|off] [--pair-loop auto|scalar] [--skin S]\n"
    "           [--dsph-bin PATH --dsph-case PATH [--dsph-args \"...\"]]\n"
    "Defaults: dp 0.005 to 2 s and 0.001 to 0.1 s on 1 and 2 threads (issue 15's table); --end overrides the\n"
    "end time; each case is written to --out. See the header of bench/dualsphysics_dam_break.cpp.\n";

double mean_neighbours(const Simulation<2>& sim) {
  const auto& P = sim.particles();
  const double support = sim.smoothing_length() * 2.0;  // Wendland C2: 2h
  double pairs = 0;
  for (auto i : sim.fluid_slots())
    sim.grid().for_each_neighbour(P.x[i], support * support, P.x, [&](std::uint32_t j, const Vec<2>&, double) {
      if (j != i) ++pairs;
    });
  return pairs / static_cast<double>(sim.fluid_count());
}

struct Measured {
  double wall = 0, front = 0, neighbours = 0, bytes_per_particle = 0;
  long steps = 0, lists_formed = 0;
  std::size_t fluid = 0, total = 0;
  std::vector<ModuleTiming> clocks;
};

Measured run_liqsph(const std::string& case_text, int threads) {
  omp_set_num_threads(threads);
  const CaseSpec spec = api::parse_case(case_text);
  const auto t0 = std::chrono::steady_clock::now();
  Simulation<2> sim(spec);
  while (sim.time() < spec.end_time - 1e-12) {
    if (auto stop = sim.step()) {
      std::fprintf(stderr, "liqsph stopped: %s\n", stop->message.c_str());
      std::exit(1);
    }
  }
  Measured m;
  m.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  m.steps = sim.steps();
  m.lists_formed = sim.pair_lists_formed();
  m.fluid = sim.fluid_count();
  m.total = sim.particles().size();
  double front = -1e300;
  for (auto i : sim.fluid_slots()) front = std::max(front, sim.particles().x[i][0]);
  m.front = front + 0.5 * spec.spacing;
  m.neighbours = mean_neighbours(sim);
  m.clocks = sim.module_timings();
  m.bytes_per_particle = static_cast<double>(sim.state_bytes()) / static_cast<double>(m.total);
  return m;
}

double run_dualsphysics(const std::string& bin, const std::string& casepath, const std::string& extra,
                        const fs::path& out, int threads, double end_time) {
  const std::string cmd = "OMP_WAIT_POLICY=passive '" + bin + "' '" + casepath + "' '" + out.string() +
                          "' -cpu -ompthreads:" + std::to_string(threads) + " -tmax:" + std::to_string(end_time) +
                          " " + extra + " > '" + (out / "dualsphysics.log").string() + "' 2>&1";
  fs::create_directories(out);
  const auto t0 = std::chrono::steady_clock::now();
  const int rc = std::system(cmd.c_str());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (rc != 0) {
    std::fprintf(stderr, "DualSPHysics failed (rc %d), see %s\n", rc, (out / "dualsphysics.log").c_str());
    std::exit(1);
  }
  return wall;
}

}  // namespace

int main(int argc, char** argv) {
  // liqsph's own OpenMP wait (a bounded spin) unless the environment chose one: the
  // issue's comparison ran both codes with OMP_WAIT_POLICY=passive (compare_dam_break.sh)
  adopt_bounded_openmp_wait(argv);
  std::vector<double> spacings{0.005, 0.001}, thread_counts{1, 2};
  double end_override = 0, skin = -1;
  int repeats = 1;
  bool ddt = true;
  std::string out_dir = "bench-out", dsph_bin, dsph_case, dsph_args, pair_loop = "auto";
  for (int k = 1; k < argc; k += 2) {
    const std::string key = argv[k];
    if (key == "--help" || key == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (k + 1 >= argc) {  // it used to be dropped, and the whole default sweep ran
      std::fprintf(stderr, "%s needs a value\n%s", key.c_str(), kUsage);
      return 2;
    }
    const std::string value = argv[k + 1];
    double number = 0;
    auto bad = [&](const char* what) {
      std::fprintf(stderr, "%s takes %s, not '%s'\n", key.c_str(), what, value.c_str());
      return 2;
    };
    if (key == "--dp") {
      if (!parse_list(value, spacings)) return bad("spacings in m > 0, separated by commas");
    } else if (key == "--end") {
      if (!positive_number(value, end_override)) return bad("an end time in s > 0");
    } else if (key == "--threads") {
      if (!parse_list(value, thread_counts)) return bad("thread counts > 0, separated by commas");
    } else if (key == "--repeats") {
      if (!positive_number(value, number) || number != std::floor(number)) return bad("a whole number > 0");
      repeats = static_cast<int>(number);
    } else if (key == "--out") {
      out_dir = value;
    } else if (key == "--ddt") {
      ddt = value != "off";
    } else if (key == "--pair-loop") {
      pair_loop = value;
    } else if (key == "--skin") {
      char* end = nullptr;
      skin = std::strtod(value.c_str(), &end);
      if (value.empty() || end != value.c_str() + value.size() || !(skin >= 0)) return bad("a skin >= 0");
    } else if (key == "--dsph-bin") {
      dsph_bin = value;
    } else if (key == "--dsph-case") {
      dsph_case = value;
    } else if (key == "--dsph-args") {
      dsph_args = value;
    } else {
      std::fprintf(stderr, "unknown option %s\n%s", key.c_str(), kUsage);
      return 2;
    }
  }
  if (dsph_bin.empty() != dsph_case.empty()) {
    std::fprintf(stderr, "--dsph-bin and --dsph-case go together\n");
    return 2;
  }
  fs::create_directories(out_dir);
  std::printf("%8s %8s %7s %7s %8s %9s %12s %8s %9s %10s %s\n", "dp", "fluid", "threads", "end(s)", "steps",
              "wall(s)", "p-steps/s", "nbrs", "front(m)", "dsph(s)", "ratio");
  for (double dp : spacings) {
    const double end_time = end_override > 0 ? end_override : dp >= 0.004 ? 2.0 : 0.1;
    const std::string text = dam_break_case(dp, end_time, ddt, pair_loop, skin).dump(2);
    char name[64];
    std::snprintf(name, sizeof name, "dualsphysics-dam-break-dp%g.json", dp);
    std::ofstream(fs::path(out_dir) / name) << text << "\n";
    for (double t : thread_counts) {
      const int threads = static_cast<int>(t);
      std::vector<Measured> runs;
      std::vector<double> dsph;
      for (int r = 0; r < repeats; ++r) {
        runs.push_back(run_liqsph(text, threads));
        if (!dsph_bin.empty())
          dsph.push_back(run_dualsphysics(dsph_bin, dsph_case, dsph_args,
                                          fs::path(out_dir) / ("dsph-" + std::to_string(threads)), threads, end_time));
      }
      std::sort(runs.begin(), runs.end(), [](const Measured& a, const Measured& b) { return a.wall < b.wall; });
      std::sort(dsph.begin(), dsph.end());
      const Measured& m = runs[runs.size() / 2];
      const double rate = double(m.fluid) * m.steps / m.wall;
      std::printf("%8g %8zu %7d %7g %8ld %9.2f %12.3e %8.2f %9.5f", dp, m.fluid, threads, end_time, m.steps, m.wall,
                  rate, m.neighbours, m.front);
      if (!dsph.empty()) std::printf(" %10.2f %.2fx", dsph[dsph.size() / 2], dsph[dsph.size() / 2] / m.wall);
      rusage usage{};
      ::getrusage(RUSAGE_SELF, &usage);
      std::printf("\n  memory: %.0f bytes per particle (%zu particles, walls included); peak RSS %.0f MB", m.bytes_per_particle,
                  m.total, usage.ru_maxrss / 1024.0);
      std::printf("\n  pair lists formed on %ld of %ld steps", m.lists_formed, m.steps);
      std::printf("\n  profile:");
      double total = 0;
      for (const auto& c : m.clocks) total += c.seconds;
      for (const auto& c : m.clocks)
        if (c.seconds > 0.005 * total) std::printf(" %s %.1f%%", c.name.c_str(), 100 * c.seconds / total);
      std::printf("\n");
      std::fflush(stdout);
    }
  }
  return 0;
}
