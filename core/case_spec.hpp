#pragma once
// CaseSpec: the typed, validated description of one simulation, independent of JSON.
// api/ builds it from the case file (schemas/case.schema.json documents every field and
// its unit); core/scene compiles it into a Simulation. All quantities are SI.
#include <array>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "core/boundary/wall_treatment_kind.hpp"
#include "core/params/parameter_block.hpp"
#include "core/physics/base_shaking.hpp"
#include "core/estimators/lateral_spread.hpp"

namespace liqsph {

// Points are stored with 3 components whatever the dimension; the unused ones are 0.
using Point = std::array<double, 3>;

enum class KernelKind { Quintic, CubicSpline, WendlandC2, Gaussian };
enum class DensityMethod { Continuity, Summation };      // eq. 3.20 or eq. 3.7
enum class ViscosityForm { Morris, Stress };             // Morris et al. 1997 or eq. 3.22
enum class BodyKind { Fluid, Wall };
enum class NoSlip { ZeroVelocity, MorrisExtrapolation };  // wall velocity in the viscous term

// Yield stress of a viscoplastic material: tau_min = constant + ratio * max(p, 0).
// Cases 1-2 of the thesis use a constant (eq. 4.1: gamma h cos(theta) sin(theta)); Case 3
// makes it proportional to each particle's confining pressure, R = cos(theta) sin(theta)
// (eq. 4.2). p is the particle's own SPH pressure (Tait, eq. 3.23), floored at 0.
//
// effective: the ratio reads the effective pressure p' = p - u instead, u the hydrostatic
// pore pressure below the case's water table (WaterTableSpec): the residual-strength
// correlations (core/rheology/residual_strength.hpp) are ratios of sigma'_v0.
struct YieldStressSpec {
  double constant = 0.0;  // Pa
  double ratio = 0.0;     // R, 1
  bool effective = false;
};

// A water table: the plane y = level of the case frame (parallel to the ground when a
// slope tilts gravity, i.e. seepage parallel to the slope, as the infinite-slope analysis
// assumes). Below it the hydrostatic pore pressure is u = density |g_y| (level - y).
struct WaterTableSpec {
  double level = 0.0;       // m, y of the case frame
  double density = 1000.0;  // of the pore water, kg/m^3
};

// How the Bingham effective viscosity mu_B + tau/gamma-dot (eq. 3.25) is kept finite as
// the shear rate goes to 0 (it is infinite at rest, the start of every run).
enum class Regularisation {
  Bilinear,       // thesis §3.4: mu_eff = min(mu_max, mu_B + tau/gamma-dot), i.e. the
                  // bi-viscosity model of O'Donovan & Tanner 1984 (rigid branch mu_max)
  Papanastasiou,  // Papanastasiou 1987: mu_B + tau (1 - exp(-m gamma-dot)) / gamma-dot
  None,           // eq. 3.25 as written; gamma-dot is floored at 1e-12 1/s. For studies of
                  // the start-up blow-up the thesis describes: runs stop on the viscous
                  // time-step condition rather than produce NaNs.
};

// Recovery of rigidity (thesis eq. 4.4): the plastic ("yield") viscosity eta_y becomes a
// function of the accumulated strain invariant gamma = sqrt(1/2 eps:eps) (eq. 4.3):
//   eta_y = A if gamma <= gamma_c, B gamma + C otherwise.
// With Table 4.4's values B gamma_c + C = 0 < A, so just above gamma_c eta_y drops to ~0
// before it rises: `continuous` uses max(A, B gamma + C) instead, which never dips.
struct RecoverySpec {
  double critical_strain = 0.1;  // gamma_c, 1
  double A = 0.1;                // Pa s
  double B = 0.0;                // Pa s (per unit strain)
  double C = 0.0;                // Pa s
  bool continuous = false;
  // Upper bound on eta_y, Pa s; 0 = none (the thesis's law). The line grows without
  // bound with the strain, and a fixed dt carries only so much viscosity (0.125 h^2 rho/dt):
  // cases that must run at the thesis's dt bound it there, and say so.
  double max_viscosity = 0.0;
};

// A material's constitutive law, selected by name from core/rheology's registry
// (core/rheology/models.def). The model's own scalars are a parameter block, declared in its
// file and checked there (core/params/parameter_block.hpp); the blocks models share follow.
struct RheologySpec {
  std::string model = "newtonian";  // a ModelEntry's name, e.g. "bingham", "pseudo_plastic"
  params::Values parameters;        // the model's block, as given (defaults filled on build)
  // Shared blocks, read where the model takes them (rheology::SharedBlocks):
  YieldStressSpec yield_stress;
  Regularisation regularisation = Regularisation::Bilinear;
  double max_viscosity = 0.0;       // bilinear cap mu_max, Pa s; 0 = the model's default
  double papanastasiou_exponent = 0.0;  // m, s
  std::optional<RecoverySpec> recovery;
  std::string json_pointer;             // where the rheology sits in the case
};

struct MaterialSpec {
  std::string name;
  double density = 1000.0;        // rho0, kg/m^3
  double sound_speed = 20.0;      // c0, m/s (Tait EOS, eq. 3.23: B = rho0 c0^2 / gamma)
  double gamma = 7.0;             // Tait exponent
  // mu, Pa s; 0 means inviscid. With a rheology, the viscosity particles start with
  // (rheology::initial_viscosity, which the case mapping stores here).
  double dynamic_viscosity = 0.0;
  std::optional<RheologySpec> rheology;  // absent: Newtonian with dynamic_viscosity
  bool viscous() const { return dynamic_viscosity > 0 || (rheology && rheology->model != "newtonian"); }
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

// Initial fields of a fluid body as expressions of x, y, z (muparser syntax; constants pi,
// _pi, _e and the body's own named constants). Empty strings keep the default.
struct InitialFieldSpec {
  std::vector<std::string> velocity;  // one expression per dimension, or empty
  std::string pressure;               // Pa; rho from the inverse Tait EOS (eq. 3.23)
  std::vector<std::pair<std::string, double>> constants;
};

struct BodySpec {
  std::string name;
  BodyKind kind = BodyKind::Fluid;
  Shape shape;
  std::string material;           // name of a MaterialSpec
  int layers = 1;                 // walls: rows of particles (polyline, ring)
  Point velocity{};               // initial velocity (fluid) or wall velocity, m/s
  std::optional<InitialFieldSpec> initial;  // fluid: initial fields as expressions
  std::string json_pointer;       // where this body sits in the case, for error messages
};

struct LennardJonesSpec {  // eq. 3.27
  double strength = 0.0;   // D, m^2/s^2 (Monaghan 1994: 5 g H)
  double cutoff = 0.0;     // r0, m; 0: lennard_jones_cutoff() (core/boundary/lennard_jones.hpp)
  int n1 = 12, n2 = 6;
};

struct WallSpec {
  std::optional<LennardJonesSpec> lennard_jones;
  bool sph_interaction = true;  // walls enter density, pressure and viscous sums (Liu & Liu)
  // How SPH-interacting wall particles take their pressure (and, for some, their velocity):
  // core/boundary/wall_treatment_kind.hpp. Adami is the default of a case that names none.
  WallTreatmentKind treatment = WallTreatmentKind::Adami;
  bool carries_pressure() const { return treatment != WallTreatmentKind::ZeroPressure; }
  NoSlip no_slip = NoSlip::ZeroVelocity;
  double morris_beta_max = 1.5;  // Morris et al. 1997 cap on the extrapolation factor
};

struct ArtificialViscositySpec {  // eqs. 3.30-3.32
  double alpha = 0.0, beta = 1.0;
  double phi_factor = 0.1;        // phi = phi_factor * h (eq. 3.31)
};

// XSPH (Monaghan 1992), eq. 4.1: the correction xsph_i = epsilon sum_j m_j / rho_ij
// (v_j - v_i) W_ij. Where it goes is a reading of the thesis (issue 12 §1):
//   Position: eq. 4.1 as printed, x^{n+1} = x^n + dt (v + xsph); momentum is untouched.
//   Velocity: the code the thesis names, Liu & Liu (2003) (time_integration: v = v + dt a
//             + av): the correction is added to the velocity once per step, and acts as a
//             viscosity of about rho epsilon M2 / (2 D dt), M2 = the kernel's second moment
//             (core/physics/xsph.hpp), which grows with h^2 and with 1/dt.
enum class XsphForm { Position, Velocity };
struct XsphSpec {
  double epsilon = 0.5;
  XsphForm form = XsphForm::Position;
  // Whether the sum runs over wall particles (velocity 0 for fixed walls), which drags the
  // fluid toward the wall: off by default, as XSPH smooths the fluid's own velocity field
  // (Monaghan 1989); the thesis's shipped cases keep it on, so that their numbers stand.
  bool over_walls = false;
};

// delta-SPH density diffusion in the continuity equation (core/physics/pair_terms.hpp):
// Molteni & Colagrossi 2009, or Fourtakas et al. 2019 (DualSPHysics's DDT), which
// subtracts the hydrostatic part so that it vanishes in a tank at rest.
enum class DensityDiffusionForm { Molteni, Fourtakas };
struct DensityDiffusionSpec {
  DensityDiffusionForm form = DensityDiffusionForm::Fourtakas;
  double delta = 0.1;  // delta, 1 (Molteni & Colagrossi 2009; DualSPHysics's default 0.1)
};

// Particle shifting after each step (core/physics/particle_shifting.hpp): Lind et al.
// 2012's Fickian shift dr = -D grad C with D = A h |v| dt (Skillen et al. 2013, as
// DualSPHysics), the normal part removed at the free surface.
struct ShiftingSpec {
  double coefficient = 2.0;         // A, 1
  // |v| in D: each particle's own speed (Skillen et al. 2013, DualSPHysics), or the largest
  // fluid speed (Sun et al. 2017's delta+-SPH, D = CFL Ma (2h)^2 = 4 h U_max dt), which
  // still shifts at the stagnation points of a vortex, where the lattice stretches most
  bool max_speed = false;
  double tensile_r = 0.2;           // R of Lind's (1 + R (W/W(dx))^n) term (Monaghan 2000)
  int tensile_n = 4;                // n of that term
  // a particle with div r below this is at the free surface: 0 = dimension-dependent
  // default (1.5 in 2D, 2.75 in 3D, DualSPHysics's ShiftTFS)
  double surface_threshold = 0.0;
  double max_shift = 0.1;           // cap on |dr| per step, in units of the spacing dx
};

struct TimeStepSpec {
  bool adaptive = false;
  double fixed_dt = 1e-4;                       // s
  double cfl = 0.25, force = 0.25, viscous = 0.125;  // Morris et al. 1997 constants
  double dt_max = 1e-2, dt_min = 1e-9;          // s
};

// How the viscous term is advanced (core/physics/implicit_viscosity.hpp).
enum class ViscositySolver {
  Explicit,  // in the pair loop; the time step obeys viscous h^2 / nu_max (Morris et al. 1997)
  Implicit,  // backward Euler of the Morris operator by Jacobi-preconditioned CG after the
             // explicit kick (as SPlisHSPlasH solves Weiler et al. 2018): no viscous dt bound
};
struct ViscositySolverSpec {
  ViscositySolver method = ViscositySolver::Explicit;
  double tolerance = 1e-8;     // CG: ||b - A v||_2 <= tolerance ||b||_2
  long max_iterations = 2000;  // CG iterations per solve
};

// Damped settling before t = 0 (core/sim/settling.cpp): for scenes at rest at t = 0.
struct SettlingSpec {
  // measured on a 0.5 m x 0.3 m tank at h = 1.3 dx (tests/validation/rest_test.cpp)
  double duration = 2.0;      // s
  double damping_time = 0.1;  // s: v *= exp(-dt / damping_time) after each step
  // "auto" (the JSON default): settle only a scene that starts at rest in equilibrium, and
  // give up (restoring the built state) once a particle moves give_up_move * spacing
  bool automatic = false;
  double give_up_move = 0.5;
};

struct StabilityLimits {
  double max_density_deviation = 0.1;  // max |rho/rho0 - 1|
  double max_speed = 1e3;              // m/s
  bool stop_on_wall_crossing = true;
  // Fixed time steps only: stop when dt exceeds this multiple of h^2 / nu_max, the explicit
  // viscous diffusion limit (Morris et al. 1997 advise 0.125 h^2/nu; the Bingham gravity
  // flow of Table 3.6 runs at 0.11 and blows up at 0.23, bench/RESULTS.md). A capped Bingham
  // viscosity or a steep recovery law can push nu far past what a fixed dt can carry; the
  // run then stops with this reason instead of blowing up. 0 turns the check off.
  double max_viscous_dt_ratio = 0.15;
};

enum class ProbeKind { Particle, Line, SurgeFront, ColumnHeight, Force };
struct ProbeSpec {
  std::string name;
  ProbeKind kind = ProbeKind::Particle;
  Point position{};                 // particle probe: nearest fluid particle at t = 0
  Point from{}, to{};               // line probe
  // the type's numeric members (a line's samples, a column's wall_x and strip_width), declared
  // with their defaults in core/sim/probe_types.cpp and resolved there
  params::Values parameters;
  std::string body;                 // force: the wall body (bodies[].name)
  std::int32_t body_index = -1;     // force: its index in CaseSpec::bodies
  std::vector<std::string> fields;  // quantities to record
  std::string json_pointer;
};

struct OutputSpec {
  std::vector<double> snapshot_times;  // s, sorted, all within [0, end_time]
  std::vector<double> dropped_snapshot_times;  // s: listed beyond end_time, not taken (a note says so)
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
  // The container's acceleration history, applied as the body force g - a(t)
  // (core/physics/base_shaking.hpp); absent: gravity alone, and no module for it.
  std::optional<BaseShakingSpec> base_shaking;
  std::optional<WaterTableSpec> water_table;  // absent: no pore pressure (u = 0)
  DensityMethod density = DensityMethod::Continuity;
  // Start each fluid body in hydrostatic balance (rho from the Tait EOS at its depth below
  // the body's top) rather than at rho0 everywhere (the thesis's code).
  bool hydrostatic_start = true;
  std::optional<ViscosityForm> viscosity;  // set when any material has mu > 0
  // eta = eta_factor h in the Morris term. Morris et al. 1997 use 0.1; on a lattice at
  // h = 1.05 dx that weakens the viscous term by ~0.7 % (the Poiseuille case shows it),
  // while particles never come closer than ~dx/2: cases that need accuracy set 0.01.
  double viscosity_eta_factor = 0.1;
  // Pair viscosity of the Morris term: the harmonic mean suits viscosities that jump
  // (a Bingham plug next to sheared soil); unset = harmonic when a rheology runs, else
  // arithmetic (the same for a constant viscosity, and one division per pair cheaper).
  std::optional<bool> viscosity_harmonic_mean;
  std::optional<ArtificialViscositySpec> artificial_viscosity;
  std::optional<XsphSpec> xsph;
  std::optional<DensityDiffusionSpec> density_diffusion;  // absent: off
  std::optional<ShiftingSpec> shifting;                    // absent: off
  WallSpec walls;

  // numerics
  KernelKind kernel = KernelKind::Quintic;
  // h = ratio * spacing. 1.05 is the thesis's; a JSON case that names none gets
  // default_smoothing_ratio() (core/kernels/lattice_stability.hpp), 1.21 for the 2D quintic
  double smoothing_ratio = 1.05;
  TimeStepSpec time_step;
  // unset: explicit (the pipeline's default); see ViscositySolverSpec
  std::optional<ViscositySolverSpec> viscosity_solver;
  std::optional<SettlingSpec> initial_settling;  // absent: the run starts from the built state
  double end_time = 1.0;           // s
  long max_steps = 100000000;
  int threads = 0;                 // 0 = OpenMP default
  long max_particles = 2000000;
  // numerics.pair_loop: the pair loop in SIMD lanes over cluster pairs where the case's
  // terms allow it (core/physics/pair_forces_clusters.hpp), or the scalar loop always
  bool cluster_pair_loop = true;
  // numerics.pair_list_skin: the cluster loops' lists reach this fraction of the support
  // further and are kept until a particle has moved half of it (core/physics/cluster_pairs.hpp,
  // PairListEpoch); 0 forms them every step
  double pair_list_skin = 0.05;

  StabilityLimits limits;
  std::vector<ProbeSpec> probes;
  OutputSpec output;
  // Site inputs of the empirical lateral-spread estimators (core/estimators/), and the
  // particle probe whose displacement along x is set beside their estimates.
  std::optional<estimators::SiteInputs> site;
  std::string site_probe;

  std::string source_json;         // the case exactly as given, stored with the results
  // What the case's choices deserve to be told, in sentences (api/advisories.hpp): valid,
  // but known to cost accuracy or rest. Printed by `liqsph validate` and `liqsph run`.
  std::vector<std::string> advisories;
};

}  // namespace liqsph
