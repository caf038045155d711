#pragma once
// CaseSpec: the typed, validated description of one simulation, independent of JSON.
// api/ builds it from the case file (schemas/case.schema.json documents every field and
// its unit); core/scene compiles it into a Simulation. All quantities are SI.
#include <array>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace liqsph {

// Points are stored with 3 components whatever the dimension; the unused ones are 0.
using Point = std::array<double, 3>;

enum class KernelKind { Quintic, CubicSpline, WendlandC2, Gaussian };
enum class DensityMethod { Continuity, Summation };      // eq. 3.20 or eq. 3.7
enum class ViscosityForm { Morris, Stress };             // Morris et al. 1997 or eq. 3.22
enum class BodyKind { Fluid, Wall };
enum class NoSlip { ZeroVelocity, MorrisExtrapolation };  // wall velocity in the viscous term

struct MaterialSpec {
  std::string name;
  double density = 1000.0;        // rho0, kg/m^3
  double sound_speed = 20.0;      // c0, m/s (Tait EOS, eq. 3.23: B = rho0 c0^2 / gamma)
  double gamma = 7.0;             // Tait exponent
  double dynamic_viscosity = 0.0; // mu, Pa s; 0 means inviscid
};

struct BoxShape {
  Point min{}, max{};
};
struct CircleShape {  // 2D disk (filled) or ring(s) of particles
  Point center{};
  double radius = 0.0;
  bool filled = true;
};
struct PolylineShape {  // 2D; wall layers are stacked on the right-hand side of travel
  std::vector<Point> points;
  bool closed = false;
};
using Shape = std::variant<BoxShape, CircleShape, PolylineShape>;

struct BodySpec {
  std::string name;
  BodyKind kind = BodyKind::Fluid;
  Shape shape;
  std::string material;           // name of a MaterialSpec
  int layers = 1;                 // walls: rows of particles (polyline, ring)
  Point velocity{};               // initial velocity (fluid) or wall velocity, m/s
  std::string json_pointer;       // where this body sits in the case, for error messages
};

struct LennardJonesSpec {  // eq. 3.27
  double strength = 0.0;   // D, m^2/s^2 (Monaghan 1994: 5 g H)
  double cutoff = 0.0;     // r0, m; 0 means "initial spacing"
  int n1 = 12, n2 = 6;
};

struct WallSpec {
  std::optional<LennardJonesSpec> lennard_jones;
  bool sph_interaction = true;  // walls enter density, pressure and viscous sums (Liu & Liu)
  bool extrapolated_pressure = true;  // Adami et al. 2012 wall pressure; false: p = 0
  NoSlip no_slip = NoSlip::ZeroVelocity;
  double morris_beta_max = 1.5;  // Morris et al. 1997 cap on the extrapolation factor
};

struct ArtificialViscositySpec {  // eqs. 3.30-3.32
  double alpha = 0.0, beta = 1.0;
  double phi_factor = 0.1;        // phi = phi_factor * h (eq. 3.31)
};

struct XsphSpec {  // eq. 4.1 (Monaghan 1992)
  double epsilon = 0.5;
};

struct TimeStepSpec {
  bool adaptive = false;
  double fixed_dt = 1e-4;                       // s
  double cfl = 0.25, force = 0.25, viscous = 0.125;  // Morris et al. 1997 constants
  double dt_max = 1e-2, dt_min = 1e-9;          // s
};

struct StabilityLimits {
  double max_density_deviation = 0.1;  // max |rho/rho0 - 1|
  double max_speed = 1e3;              // m/s
  bool stop_on_wall_crossing = true;
};

enum class ProbeKind { Particle, Line, SurgeFront, ColumnHeight };
struct ProbeSpec {
  std::string name;
  ProbeKind kind = ProbeKind::Particle;
  Point position{};                 // particle probe: nearest fluid particle at t = 0
  Point from{}, to{};               // line probe
  int samples = 50;                 // line probe
  double strip_width = 0.0;         // column height: x-range [x_wall, x_wall + width]; 0 = 2 dx
  double wall_x = 0.0;              // column height: x of the wall the column stands on
  std::vector<std::string> fields;  // quantities to record
  std::string json_pointer;
};

struct OutputSpec {
  std::vector<double> snapshot_times;  // s
  double probe_interval = 0.0;         // s; 0 = every step
  std::vector<std::string> snapshot_fields;  // empty = all available
};

struct CaseSpec {
  std::string name;
  int dimension = 2;
  double spacing = 0.0;            // initial particle spacing dx, m
  Point domain_min{}, domain_max{};
  std::array<bool, 3> periodic{};  // periodic along x, y, z (wraps at the domain box)

  std::vector<MaterialSpec> materials;
  std::vector<BodySpec> bodies;

  // physics
  Point gravity{};                 // m/s^2, after any slope rotation
  DensityMethod density = DensityMethod::Continuity;
  // Start each fluid body in hydrostatic balance (rho from the Tait EOS at its depth below
  // the body's top) rather than at rho0 everywhere (the thesis's code).
  bool hydrostatic_start = true;
  std::optional<ViscosityForm> viscosity;  // set when any material has mu > 0
  // eta = eta_factor h in the Morris term. Morris et al. 1997 use 0.1; on a lattice at
  // h = 1.05 dx that weakens the viscous term by ~0.7 % (the Poiseuille case shows it),
  // while particles never come closer than ~dx/2: cases that need accuracy set 0.01.
  double viscosity_eta_factor = 0.1;
  std::optional<ArtificialViscositySpec> artificial_viscosity;
  std::optional<XsphSpec> xsph;
  WallSpec walls;

  // numerics
  KernelKind kernel = KernelKind::Quintic;
  double smoothing_ratio = 1.05;   // h = ratio * spacing
  TimeStepSpec time_step;
  double end_time = 1.0;           // s
  long max_steps = 100000000;
  int threads = 0;                 // 0 = OpenMP default
  long max_particles = 2000000;

  StabilityLimits limits;
  std::vector<ProbeSpec> probes;
  OutputSpec output;

  std::string source_json;         // the case exactly as given, stored with the results
};

}  // namespace liqsph
