// A complete valid case parses to the expected CaseSpec; a minimal one gets the defaults.
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "api/case_parser.hpp"

namespace {

using namespace liqsph;

std::string read_text(const std::string& relative) {
  std::ifstream in(std::string(LIQSPH_SOURCE_DIR) + "/" + relative);
  EXPECT_TRUE(in.good()) << relative;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const char* kMinimal = R"({
  "name": "minimal", "spacing": 0.02,
  "domain": {"min": [0, 0], "max": [1, 1]},
  "materials": {"water": {"density": 1000, "sound_speed": 20}},
  "bodies": [
    {"kind": "fluid", "material": "water", "box": {"min": [0, 0], "max": [0.4, 0.4]}},
    {"kind": "wall", "polyline": {"points": [[0, 0], [1, 0]]}}
  ],
  "numerics": {"end_time": 1.0},
  "probes": [{"name": "p", "type": "particle", "position": [0.2, 0.2]},
             {"name": "l", "type": "line", "from": [0.1, 0.1], "to": [0.3, 0.1]}]
})";

TEST(ParseValid, FullCaseValues) {
  const std::string text = read_text("tests/api/data/full_case.json");
  const CaseSpec s = api::parse_case(text);

  EXPECT_EQ(s.name, "dam-break on a slope");
  EXPECT_EQ(s.dimension, 2);
  EXPECT_DOUBLE_EQ(s.spacing, 0.01);
  EXPECT_DOUBLE_EQ(s.domain_max[0], 2.0);
  EXPECT_DOUBLE_EQ(s.domain_max[1], 1.0);
  EXPECT_TRUE(s.periodic[0]);
  EXPECT_FALSE(s.periodic[1]);
  EXPECT_EQ(s.source_json, text);

  // Materials keep the file order; kinematic viscosity becomes mu = nu * rho0.
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.materials[0].name, "water");
  EXPECT_NEAR(s.materials[0].dynamic_viscosity, 1e-3, 1e-15);
  EXPECT_DOUBLE_EQ(s.materials[0].gamma, 7.0);
  EXPECT_DOUBLE_EQ(s.materials[0].sound_speed, 30.0);
  EXPECT_EQ(s.materials[1].name, "mud");
  EXPECT_DOUBLE_EQ(s.materials[1].density, 1800.0);
  EXPECT_DOUBLE_EQ(s.materials[1].dynamic_viscosity, 5.0);

  // Bodies: shapes, wall material default, layers, velocity, pointers.
  ASSERT_EQ(s.bodies.size(), 3u);
  EXPECT_EQ(s.bodies[0].kind, BodyKind::Fluid);
  const auto& box = std::get<BoxShape>(s.bodies[0].shape);
  EXPECT_DOUBLE_EQ(box.max[0], 0.5);
  EXPECT_EQ(s.bodies[1].kind, BodyKind::Wall);
  EXPECT_EQ(s.bodies[1].material, "water");
  EXPECT_EQ(s.bodies[1].layers, 3);
  const auto& line = std::get<PolylineShape>(s.bodies[1].shape);
  ASSERT_EQ(line.points.size(), 3u);
  EXPECT_DOUBLE_EQ(line.points[2][0], 2.0);
  EXPECT_FALSE(line.closed);
  const auto& circle = std::get<CircleShape>(s.bodies[2].shape);
  EXPECT_DOUBLE_EQ(circle.radius, 0.1);
  EXPECT_TRUE(circle.filled);
  EXPECT_DOUBLE_EQ(s.bodies[2].velocity[0], 0.5);
  EXPECT_EQ(s.bodies[2].material, "mud");
  EXPECT_EQ(s.bodies[2].json_pointer, "/bodies/2");

  // Slope: theta = atan(2 / 100), gravity = (g sin, -g cos, 0).
  const double theta = std::atan(0.02);
  EXPECT_NEAR(s.gravity[0], 9.81 * std::sin(theta), 1e-12);
  EXPECT_NEAR(s.gravity[1], -9.81 * std::cos(theta), 1e-12);
  EXPECT_DOUBLE_EQ(s.gravity[2], 0.0);
  EXPECT_NEAR(s.gravity[0], 0.196161, 1e-6);

  EXPECT_EQ(s.density, DensityMethod::Summation);
  ASSERT_TRUE(s.viscosity.has_value());
  EXPECT_EQ(*s.viscosity, ViscosityForm::Stress);
  ASSERT_TRUE(s.artificial_viscosity.has_value());
  EXPECT_DOUBLE_EQ(s.artificial_viscosity->alpha, 0.05);
  EXPECT_DOUBLE_EQ(s.artificial_viscosity->beta, 0.0);  // a missing member: the default
  EXPECT_DOUBLE_EQ(s.artificial_viscosity->phi_factor, 0.1);
  ASSERT_TRUE(s.xsph.has_value());
  EXPECT_DOUBLE_EQ(s.xsph->epsilon, 0.5);
  ASSERT_TRUE(s.walls.lennard_jones.has_value());
  EXPECT_DOUBLE_EQ(s.walls.lennard_jones->strength, 24.5);
  EXPECT_DOUBLE_EQ(s.walls.lennard_jones->cutoff, 0.0);
  EXPECT_EQ(s.walls.lennard_jones->n1, 12);
  EXPECT_EQ(s.walls.lennard_jones->n2, 6);
  EXPECT_EQ(s.walls.no_slip, NoSlip::MorrisExtrapolation);
  EXPECT_TRUE(s.walls.sph_interaction);
  EXPECT_DOUBLE_EQ(s.walls.morris_beta_max, 1.5);

  EXPECT_EQ(s.kernel, KernelKind::WendlandC2);
  EXPECT_DOUBLE_EQ(s.smoothing_ratio, 1.3);
  EXPECT_TRUE(s.time_step.adaptive);
  EXPECT_DOUBLE_EQ(s.time_step.cfl, 0.2);
  EXPECT_DOUBLE_EQ(s.time_step.force, 0.25);
  EXPECT_DOUBLE_EQ(s.time_step.viscous, 0.125);
  EXPECT_DOUBLE_EQ(s.time_step.dt_max, 1e-3);
  EXPECT_DOUBLE_EQ(s.time_step.dt_min, 1e-9);
  EXPECT_DOUBLE_EQ(s.end_time, 2.5);
  EXPECT_EQ(s.threads, 4);
  EXPECT_EQ(s.max_steps, 100000000);
  EXPECT_EQ(s.max_particles, 2000000);
  EXPECT_DOUBLE_EQ(s.limits.max_speed, 50.0);
  EXPECT_DOUBLE_EQ(s.limits.max_density_deviation, 0.1);

  ASSERT_EQ(s.probes.size(), 4u);
  EXPECT_EQ(s.probes[0].kind, ProbeKind::Particle);
  EXPECT_EQ(s.probes[0].fields, (std::vector<std::string>{"displacement", "velocity"}));
  EXPECT_EQ(s.probes[1].kind, ProbeKind::Line);
  EXPECT_EQ(s.probes[1].parameters["samples"], 20);
  EXPECT_DOUBLE_EQ(s.probes[1].to[1], 0.5);
  EXPECT_EQ(s.probes[1].fields, (std::vector<std::string>{"velocity", "pressure"}));
  EXPECT_EQ(s.probes[2].kind, ProbeKind::SurgeFront);
  EXPECT_EQ(s.probes[3].kind, ProbeKind::ColumnHeight);
  EXPECT_DOUBLE_EQ(s.probes[3].parameters["strip_width"], 0.0);
  EXPECT_EQ(s.probes[3].json_pointer, "/probes/3");

  EXPECT_EQ(s.output.snapshot_times, (std::vector<double>{0.1, 0.5}));  // sorted
  EXPECT_DOUBLE_EQ(s.output.probe_interval, 0.01);
  EXPECT_EQ(s.output.snapshot_fields.size(), 3u);
}

TEST(ParseValid, MinimalCaseGetsDefaults) {
  const CaseSpec s = api::parse_case(std::string(kMinimal));
  EXPECT_EQ(s.dimension, 2);
  EXPECT_EQ(s.bodies[0].name, "body0");
  EXPECT_EQ(s.bodies[1].material, "water");  // wall: material of the first fluid body
  EXPECT_EQ(s.bodies[1].layers, 1);
  EXPECT_DOUBLE_EQ(s.gravity[1], 0.0);
  EXPECT_FALSE(s.viscosity.has_value());  // inviscid materials only
  // artificial viscosity alpha = 0.01, beta = 0 (DualSPHysics's default; schema)
  ASSERT_TRUE(s.artificial_viscosity.has_value());
  EXPECT_DOUBLE_EQ(s.artificial_viscosity->alpha, 0.01);
  EXPECT_DOUBLE_EQ(s.artificial_viscosity->beta, 0.0);
  EXPECT_FALSE(s.xsph.has_value());
  EXPECT_FALSE(s.walls.lennard_jones.has_value());
  EXPECT_EQ(s.density, DensityMethod::Continuity);
  EXPECT_EQ(s.kernel, KernelKind::Quintic);
  EXPECT_DOUBLE_EQ(s.smoothing_ratio, 1.21);  // the 2D quintic's most stable lattice
  ASSERT_TRUE(s.initial_settling.has_value());
  EXPECT_TRUE(s.initial_settling->automatic);
  EXPECT_FALSE(s.time_step.adaptive);
  EXPECT_DOUBLE_EQ(s.time_step.fixed_dt, 1e-4);
  EXPECT_EQ(s.probes[0].fields, (std::vector<std::string>{"displacement", "velocity"}));
  EXPECT_EQ(s.probes[1].fields, (std::vector<std::string>{"velocity"}));
  EXPECT_EQ(s.probes[1].parameters["samples"], 50);
  EXPECT_TRUE(s.output.snapshot_times.empty());
  EXPECT_TRUE(s.output.snapshot_fields.empty());
  EXPECT_TRUE(s.limits.stop_on_wall_crossing);
}

TEST(ParseValid, SlopeAngleAndDynamicViscosity) {
  auto doc = nlohmann::json::parse(kMinimal);
  doc["physics"] = {{"slope", {{"angle_deg", 30.0}}}};  // g defaults to 9.81
  doc["materials"]["water"]["dynamic_viscosity"] = 0.002;
  const CaseSpec s = api::parse_case(doc);
  EXPECT_NEAR(s.gravity[0], 9.81 * 0.5, 1e-12);
  EXPECT_NEAR(s.gravity[1], -9.81 * std::sqrt(3.0) / 2, 1e-12);
  EXPECT_DOUBLE_EQ(s.materials[0].dynamic_viscosity, 0.002);
  ASSERT_TRUE(s.viscosity.has_value());
  EXPECT_EQ(*s.viscosity, ViscosityForm::Morris);
  EXPECT_EQ(s.source_json, doc.dump());
}

TEST(ParseValid, ThreeDimensionalBox) {
  auto doc = nlohmann::json::parse(R"({
    "name": "cube", "dimension": 3, "spacing": 0.1,
    "domain": {"min": [0, 0, 0], "max": [1, 1, 1], "periodic": ["x", "z"]},
    "materials": {"water": {"density": 1000, "sound_speed": 20}},
    "bodies": [{"kind": "fluid", "material": "water", "box": {"min": [0, 0, 0], "max": [1, 0.5, 1]}}],
    "physics": {"gravity": [0, -9.81, 0]},
    "numerics": {"end_time": 0.5, "time_step": {"mode": "fixed", "dt": 0.001}}
  })");
  const CaseSpec s = api::parse_case(doc);
  EXPECT_EQ(s.dimension, 3);
  EXPECT_TRUE(s.periodic[0]);
  EXPECT_FALSE(s.periodic[1]);
  EXPECT_TRUE(s.periodic[2]);
  EXPECT_DOUBLE_EQ(std::get<BoxShape>(s.bodies[0].shape).max[2], 1.0);
  EXPECT_DOUBLE_EQ(s.time_step.fixed_dt, 0.001);
  // a 3D case that names no kernel gets the Wendland C2 at 1.05 dx, where a tank holds at
  // rest (core/kernels/lattice_stability.hpp); one that names the quintic gets its 1.32
  EXPECT_EQ(s.kernel, KernelKind::WendlandC2);
  EXPECT_DOUBLE_EQ(s.smoothing_ratio, 1.05);
  doc["numerics"]["kernel"] = "quintic";
  const CaseSpec q = api::parse_case(doc);
  EXPECT_EQ(q.kernel, KernelKind::Quintic);
  EXPECT_DOUBLE_EQ(q.smoothing_ratio, 1.32);
}

}  // namespace
