// Still water under the default settings (issue 9 §3, §6): a tank of water described in
// JSON with nothing but its geometry, material and gravity stays at rest, and the automatic
// settling that makes it so leaves every scene that is not at rest exactly as built.
//
// The defaults that do it (schemas/case.schema.json, bench/RESULTS.md "Still water at rest"):
//   - smoothing_ratio 1.21, where the quintic's square start lattice is most stable under
//     compression (core/kernels/lattice_stability.hpp; at the thesis's 1.05 a row-shear mode
//     takes a tank away from rest within a second);
//   - artificial viscosity alpha = 0.01 (without it the settled tank leaves rest after ~20 s);
//   - initial_settling "auto": a damped settling for a scene at rest, which removes the
//     free-surface rows' imbalance (0.1 g) that no starting profile can balance.
// The long version (60 s of the 1 m x 0.5 m tank) is bench_still_water_rest.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "api/case_parser.hpp"
#include "core/scene/hydrostatic.hpp"
#include "core/sim/simulation.hpp"
#include "tests/validation/case_files.hpp"

namespace liqsph {
namespace {

constexpr double kG = 9.81;

// A W x H tank behind 4 rows of wall particles, c0 = 10 sqrt(g H), every option at its
// default: cases/still-water-tank.json at another size.
std::string tank_json(double W, double H, double dx, double end_time = 4.0, const char* walls = "") {
  char buf[1400];
  std::snprintf(buf, sizeof buf, R"({
    "name": "tank", "dimension": 2, "spacing": %g,
    "domain": {"min": [%g, %g], "max": [%g, %g]},
    "materials": {"water": {"density": 1000, "sound_speed": %g, "kinematic_viscosity": 1e-6}},
    "bodies": [
      {"name": "water", "kind": "fluid", "material": "water", "box": {"min": [0, 0], "max": [%g, %g]}},
      {"name": "tank", "kind": "wall", "polyline": {"points": [[0, %g], [0, 0], [%g, 0], [%g, %g]]}, "layers": 4}
    ],
    "physics": {"gravity": [0, -9.81]%s},
    "numerics": {"end_time": %g}
  })",
                dx, -6 * dx, -6 * dx, W + 6 * dx, 1.6 * H, 10 * std::sqrt(kG * H), W, H, 1.4 * H, W, W, 1.4 * H, walls,
                end_time);
  return buf;
}

// max |v| / sqrt(g H) and the largest pressure error deeper than 3 h, as a fraction of
// rho0 g (H - y), of a W x H tank from the settled start to its end time.
struct Rest {
  double v_max = 0, p_err = 0;
  double p_err_of_floor = 0;  // the same errors as a fraction of rho0 g H
};
template <int D = 2>
Rest hold(const CaseSpec& spec, double H) {
  Simulation<D> sim(spec);
  const double scale = std::sqrt(kG * H);
  std::printf("settling: %s\n", sim.settling_summary().c_str());
  EXPECT_EQ(sim.settling_summary().rfind("auto: settled", 0), 0u) << sim.settling_summary();
  const MaterialSpec& mat = spec.materials[0];
  const double B = mat.density * mat.sound_speed * mat.sound_speed / mat.gamma;
  const double deep = H - 3 * sim.smoothing_length();
  double v_max = 0, p_err = 0, p_err_of_floor = 0, next = 0.5;
  while (sim.time() < spec.end_time - 1e-9) {
    if (const auto stop = sim.step()) {
      ADD_FAILURE() << "stopped at t = " << sim.time() << " s: " << stop->message;
      return {1e9, 1e9, 1e9};
    }
    if (sim.steps() % 20) continue;
    for (auto i : sim.fluid_slots()) {
      const auto& P = sim.particles();
      v_max = std::max(v_max, P.v[i].norm() / scale);
      if (P.x[i][1] < deep) {
        const double ref = tait_hydrostatic_pressure(mat.density, B, mat.gamma, kG, H - P.x[i][1]);
        p_err = std::max(p_err, std::abs(P.p[i] - ref) / (mat.density * kG * (H - P.x[i][1])));
        p_err_of_floor = std::max(p_err_of_floor, std::abs(P.p[i] - ref) / (mat.density * kG * H));
      }
    }
    if (sim.time() >= next) {
      std::printf("t = %.1f s: max |v| / sqrt(g H) %.2e, pressure error %.2e\n", sim.time(), v_max, p_err);
      next += 0.5;
    }
  }
  return {v_max, p_err, p_err_of_floor};
}

TEST(LongRest, TheDefaultsHoldATankOfWaterAtRest) {
  const double H = 0.25;
  const CaseSpec spec = api::parse_case(tank_json(0.5, H, 0.0125));
  EXPECT_DOUBLE_EQ(spec.smoothing_ratio, 1.21);
  const Rest r = hold(spec, H);
  // the issue's bounds: |v| below 1e-3 sqrt(g H), pressure within 1 % of rho0 g (H - y)
  EXPECT_LT(r.v_max, 1e-3);
  EXPECT_LT(r.p_err, 1e-2);
}

// Lennard-Jones walls on top of the extrapolated pressure (D = 5 g H, Monaghan 1994) with
// their default cut-off, half a spacing: the repulsion never engages at rest.
TEST(LongRest, LennardJonesOverExtrapolatedPressureStaysAtRest) {
  const double H = 0.25;
  const CaseSpec spec =
      api::parse_case(tank_json(0.5, H, 0.0125, 2.0, R"(, "walls": {"lennard_jones": {"strength": 12.26}})"));
  ASSERT_TRUE(spec.walls.lennard_jones && spec.walls.carries_pressure());
  const Rest r = hold(spec, H);
  EXPECT_LT(r.v_max, 1e-3);
  EXPECT_LT(r.p_err, 1e-2);
}

// The Morris et al. (1997) no-slip wall velocity, the other wall treatment of the viscous
// term: at rest it must change nothing (the mirrored velocity of a fluid at rest is zero).
TEST(LongRest, MorrisNoSlipWallsStayAtRest) {
  const double H = 0.25;
  const CaseSpec spec =
      api::parse_case(tank_json(0.5, H, 0.0125, 2.0, R"(, "walls": {"no_slip": "morris_extrapolation"})"));
  ASSERT_TRUE(spec.walls.treatment == WallTreatmentKind::Adami);
  ASSERT_EQ(spec.walls.no_slip, NoSlip::MorrisExtrapolation);
  const Rest r = hold(spec, H);
  EXPECT_LT(r.v_max, 1e-3);
  EXPECT_LT(r.p_err, 1e-2);
}

// A 3D tank (gravity -y) described with nothing but its geometry: the defaults give it the
// Wendland C2 at 1.05 dx, where it stays at rest; with the quintic at its best 3D ratio
// (1.32) a bulk mode grows past the bound within seconds (bench/RESULTS.md, "Still water in
// 3D").
std::string tank_json_3d(double W, double H, double dx, double end_time) {
  const double t = 4 * dx, top = H + 0.1;
  char buf[2000];
  std::snprintf(buf, sizeof buf, R"({
    "name": "tank-3d", "dimension": 3, "spacing": %g,
    "domain": {"min": [%g, %g, %g], "max": [%g, %g, %g]},
    "materials": {"water": {"density": 1000, "sound_speed": %g, "kinematic_viscosity": 1e-6}},
    "bodies": [
      {"name": "water", "kind": "fluid", "material": "water", "box": {"min": [0, 0, 0], "max": [%g, %g, %g]}},
      {"name": "floor", "kind": "wall", "box": {"min": [%g, %g, %g], "max": [%g, 0, %g]}},
      {"name": "x-", "kind": "wall", "box": {"min": [%g, 0, %g], "max": [0, %g, %g]}},
      {"name": "x+", "kind": "wall", "box": {"min": [%g, 0, %g], "max": [%g, %g, %g]}},
      {"name": "z-", "kind": "wall", "box": {"min": [0, 0, %g], "max": [%g, %g, 0]}},
      {"name": "z+", "kind": "wall", "box": {"min": [0, 0, %g], "max": [%g, %g, %g]}}
    ],
    "physics": {"gravity": [0, -9.81, 0]},
    "numerics": {"end_time": %g}
  })",
                dx, -t - dx, -t - dx, -t - dx, W + t + dx, top + dx, W + t + dx, 10 * std::sqrt(kG * H),  //
                W, H, W,                                                                               //
                -t, -t, -t, W + t, W + t,                                                              //
                -t, -t, top, W + t,                                                                    //
                W, -t, W + t, top, W + t,                                                              //
                -t, W, top,                                                                            //
                W, W, top, W + t,                                                                      //
                end_time);
  return buf;
}

// The velocity holds far inside the bound (5e-7 sqrt(g H)). The pressure of the settled 3D
// packing converges to the hydrostatic profile slowly: its largest error deeper than 3 h
// is 1.4 % of rho0 g H at this tank's 6 rows, 1.25 % at 8 and 0.76 % at 12
// (cases/still-water-tank-3d.json); against the local rho0 g (H - y) the particles at the
// vertical edges where two walls meet stay about 2 % off (bench/RESULTS.md, "Still water
// in 3D"). So this coarse test bounds it at 2 % and 3 %.
TEST(LongRest, TheDefaultsHoldATankAtRestIn3D) {
  const double H = 0.15;
  const CaseSpec spec = api::parse_case(tank_json_3d(0.2, H, 0.025, 1.0));
  EXPECT_EQ(spec.kernel, KernelKind::WendlandC2);
  EXPECT_DOUBLE_EQ(spec.smoothing_ratio, 1.05);
  const Rest r = hold<3>(spec, H);
  EXPECT_LT(r.v_max, 1e-3);
  EXPECT_LT(r.p_err_of_floor, 2e-2);
  EXPECT_LT(r.p_err, 3e-2);
}

// Positions by particle id, to compare two builds of a case.
std::map<std::int32_t, Vec<2>> positions(const Simulation<2>& sim) {
  std::map<std::int32_t, Vec<2>> out;
  for (auto i : sim.fluid_slots()) out[sim.particles().id[i]] = sim.particles().x[i];
  return out;
}

TEST(LongRest, AutoSettlingLeavesADamBreakAsBuilt) {
  CaseSpec spec = testing::load_case("dam-break.json");  // it says "off", as the thesis's cases do
  spec.initial_settling = SettlingSpec{};                 // the default a new case gets
  spec.initial_settling->automatic = true;
  Simulation<2> with(spec);
  EXPECT_EQ(with.settling_summary().rfind("auto: not settled (a particle feels", 0), 0u) << with.settling_summary();
  spec.initial_settling.reset();
  Simulation<2> without(spec);
  EXPECT_EQ(positions(with), positions(without));
}

// A free face is refused up front; a scene that passes the test and still moves more than
// give_up_move spacings during the settling gets it given up, and the run starts from the
// built state bit for bit. The tank's surface rows move 0.23 spacings while they settle, so a
// give_up_move of 0.05 takes that path.
TEST(LongRest, AutoSettlingGivesUpWhenAParticleMovesAndRestoresTheBuiltState) {
  CaseSpec spec = api::parse_case(tank_json(0.5, 0.25, 0.0125, 0.1));
  spec.initial_settling->give_up_move = 0.05;
  Simulation<2> with(spec);
  std::printf("settling: %s\n", with.settling_summary().c_str());
  EXPECT_EQ(with.settling_summary().rfind("auto: given up (a particle moved", 0), 0u) << with.settling_summary();
  EXPECT_EQ(with.time(), 0.0);
  EXPECT_EQ(with.steps(), 0);
  spec.initial_settling.reset();
  Simulation<2> without(spec);
  EXPECT_EQ(positions(with), positions(without));
  for (auto i : with.fluid_slots()) EXPECT_EQ(with.particles().v[i].norm(), 0.0);
  // the forces of t = 0 are the built state's too
  std::map<std::int32_t, Vec<2>> a_with, a_without;
  for (auto i : with.fluid_slots()) a_with[with.particles().id[i]] = with.particles().a[i];
  for (auto i : without.fluid_slots()) a_without[without.particles().id[i]] = without.particles().a[i];
  EXPECT_EQ(a_with, a_without);
}

// A wide column (4 m x 0.1 m) with a free face: its face feels more than 0.5 g across
// gravity, so it is not settled at all.
TEST(LongRest, AutoSettlingRefusesAFreeFace) {
  std::string json = R"({
    "name": "wide-column", "dimension": 2, "spacing": 0.01,
    "domain": {"min": [-0.06, -0.06], "max": [5.0, 0.3]},
    "materials": {"water": {"density": 1000, "sound_speed": 10, "kinematic_viscosity": 1e-6}},
    "bodies": [
      {"name": "water", "kind": "fluid", "material": "water", "box": {"min": [0, 0], "max": [4.0, 0.1]}},
      {"name": "tank", "kind": "wall", "polyline": {"points": [[0, 0.2], [0, 0], [4.9, 0]]}, "layers": 4}
    ],
    "physics": {"gravity": [0, -9.81]},
    "numerics": {"end_time": 0.1}
  })";
  Simulation<2> sim(api::parse_case(json));
  EXPECT_EQ(sim.settling_summary().rfind("auto: not settled (a particle feels", 0), 0u) << sim.settling_summary();
}

}  // namespace
}  // namespace liqsph

namespace liqsph {
namespace {

// The generalized wall of Adami et al. 2012 (core/boundary/generalized_adami.cpp): its
// mirrored velocity of a fluid at rest is zero, so the tank holds rest as the default does.
TEST(LongRest, GeneralizedAdamiWallsStayAtRest) {
  const double H = 0.25;
  const CaseSpec spec =
      api::parse_case(tank_json(0.5, H, 0.0125, 2.0, R"(, "walls": {"treatment": "generalized_adami"})"));
  ASSERT_EQ(spec.walls.treatment, WallTreatmentKind::GeneralizedAdami);
  const Rest r = hold(spec, H);
  EXPECT_LT(r.v_max, 1e-3);
  EXPECT_LT(r.p_err, 1e-2);
}

// mDBC (core/boundary/mdbc.cpp) at t = 0: each floor particle's pressure, extrapolated from
// its ghost node in the fluid (with the density diffusion mdbc needs), is the hydrostatic
// pressure at its own depth below the surface, rho0 g (H - y) with y < 0, to the start
// lattice's 1 % (measured 0.35 %); its walls hold the column without a Lennard-Jones force.
TEST(LongRest, MdbcWallsCarryTheHydrostaticPressureBelowTheFloor) {
  const double H = 0.25, dx = 0.0125;
  std::string text = tank_json(0.5, H, dx, 0.1, R"(, "walls": {"treatment": "mdbc"}, "density_diffusion": {})");
  text.replace(text.find("\"end_time\""), 0, "\"initial_settling\": \"off\", ");
  const CaseSpec spec = api::parse_case(text);
  Simulation<2> sim(spec);
  const auto& P = sim.particles();
  const MaterialSpec& mat = spec.materials[0];
  const double B = mat.density * mat.sound_speed * mat.sound_speed / mat.gamma;
  int floor = 0;
  double worst = 0;
  for (std::uint32_t i = 0; i < P.size(); ++i) {
    if (P.kind[i] != ParticleKind::Wall || P.x[i][1] > 0 || P.x[i][0] < 0.1 || P.x[i][0] > 0.4) continue;
    const double ref = tait_hydrostatic_pressure(mat.density, B, mat.gamma, kG, H - P.x[i][1]);
    worst = std::max(worst, std::abs(P.p[i] - ref) / (mat.density * kG * H));
    ++floor;
  }
  std::printf("mDBC floor: %d particles, largest pressure error %.2f %% of rho0 g H\n", floor, 100 * worst);
  EXPECT_GT(floor, 60);
  EXPECT_LT(worst, 0.01);
  for (int k = 0; k < 1000; ++k) ASSERT_FALSE(sim.step().has_value());
  EXPECT_EQ(sim.monitors().wall_crossings, 0);
}

}  // namespace
}  // namespace liqsph
