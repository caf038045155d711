#include "api/semantic_checks.hpp"

#include "api/case_mapping.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <string>

#include "api/json_pointer.hpp"
#include "core/error.hpp"
#include "core/boundary/lennard_jones.hpp"
#include "core/fields.hpp"
#include "core/kernels/kernels.hpp"
#include "core/rheology/rheology.hpp"
#include "core/scene/fill.hpp"
#include "core/scene/initial_fields.hpp"

namespace liqsph::api::detail {

using nlohmann::json;

namespace {

constexpr const char* kAxis = "xyz";

std::string num(double v) { return json(v).dump(); }

std::string known_fields() {
  std::string out;
  for (const auto& f : available_fields()) out += (out.empty() ? "" : ", ") + std::string(f.name);
  return out;
}

// Why `name` cannot be an HDF5 link name, or "" when it can. A probe is stored as the group
// /probes/<name> (core/io/LAYOUT.md): HDF5 names are C strings split at '/', and "." and
// ".." are the group itself and its parent. Refused here, not at run time, where the run
// would fail after it was accepted ("x\u0000a" and "x\u0000b" would even collide as "x").
std::string link_name_problem(const std::string& name) {
  if (name.find('\0') != std::string::npos) return "holds a NUL character, which an HDF5 name cannot";
  if (name.find('/') != std::string::npos) return "holds '/', which HDF5 reads as a path separator";
  if (name == "." || name == "..") return "is reserved by HDF5 (the group itself or its parent)";
  return {};
}

class Checker {
 public:
  Checker(const json& doc, const CaseSpec& spec) : doc_(doc), spec_(spec), dim_(spec.dimension) {}

  std::vector<Violation> run() {
    domain();
    grid();
    bodies();
    physics();
    time_step();
    probes();
    site_and_yield_stress();
    output();
    return std::move(out_);
  }

 private:
  void add(std::string pointer, std::string rule, std::string message) {
    out_.push_back({std::move(pointer), std::move(rule), std::move(message)});
  }

  // Vector at doc pointer `pointer` must have `dimension` components.
  bool vec_ok(const std::string& pointer) {
    const json& v = doc_.at(json::json_pointer(pointer));
    if (static_cast<int>(v.size()) == dim_) return true;
    add(pointer, "dimension",
        "has " + std::to_string(v.size()) + " components but the case is " + std::to_string(dim_) +
            "D");
    return false;
  }

  bool has(const std::string& pointer) const { return doc_.contains(json::json_pointer(pointer)); }

  // Box [lo, hi] within the domain (with a relative tolerance)?
  std::string outside_axes(const Point& lo, const Point& hi) const {
    std::string axes;
    for (int d = 0; d < dim_; ++d)
      if (lo[d] < spec_.domain_min[d] - tol_ || hi[d] > spec_.domain_max[d] + tol_) axes += kAxis[d];
    return axes;
  }

  void require_inside(const std::string& pointer, const std::string& what, const Point& lo,
                      const Point& hi) {
    if (!domain_ok_) return;
    const std::string axes = outside_axes(lo, hi);
    if (axes.empty()) return;
    std::string msg = what + " reaches outside the domain along ";
    for (std::size_t i = 0; i < axes.size(); ++i) msg += (i ? ", " : "") + std::string(1, axes[i]);
    add(pointer, "inside_domain", msg);
  }

  void domain() {
    const bool min_ok = vec_ok("/domain/min");
    const bool lengths = vec_ok("/domain/max") && min_ok;
    domain_ok_ = lengths;
    if (lengths) {
      double extent = 0;
      for (int d = 0; d < dim_; ++d) {
        const double lo = spec_.domain_min[d], hi = spec_.domain_max[d];
        extent = std::max(extent, std::abs(hi - lo));
        if (lo < hi) continue;
        domain_ok_ = false;
        add("/domain", "bounds",
            std::string("min ") + kAxis[d] + " = " + num(lo) + " must be < max " + kAxis[d] + " = " +
                num(hi));
      }
      tol_ = 1e-9 * extent;
    }
    if (!has("/domain/periodic")) return;
    const json& periodic = doc_["domain"]["periodic"];
    unique_items("/domain/periodic", periodic);
    for (std::size_t k = 0; k < periodic.size(); ++k) {
      const std::string axis = periodic[k].get<std::string>();
      const int d = axis.at(0) - 'x';
      if (d >= dim_) {
        add(child_pointer("/domain/periodic", k), "dimension",
            "periodic axis '" + axis + "' does not exist in " + std::to_string(dim_) + "D");
        continue;
      }
      // the neighbour grid (core/neighbours/cell_grid.hpp) needs 5 half-support cells
      // along a periodic axis, or its block of cells would wrap onto itself
      const double support = kernels::kernel_support(spec_.kernel) * spec_.smoothing_ratio * spec_.spacing;
      const double length = spec_.domain_max[d] - spec_.domain_min[d];
      if (support > 0 && std::floor(length * 2 / support) < 5)
        add(child_pointer("/domain/periodic", k), "periodic_length",
            "periodic axis '" + axis + "' is " + num(length) + " m long, shorter than 2.5 kernel supports (" +
                num(2.5 * support) + " m at spacing " + num(spec_.spacing) + " m and h = " +
                num(spec_.smoothing_ratio) + " spacing)");
    }
  }

  // The engine's neighbour grids are dense over the domain and indexed with int.
  void grid() {
    if (!domain_ok_) return;
    const double cells = estimate_grid_cells(spec_);
    if (!(cells <= 2147483647.0))
      add("/domain", "grid_size",
          "the neighbour grid over this domain needs " + approx_count(cells) +
              " cells (domain / half a kernel support, per axis), more than 2147483647: shrink the domain or raise spacing");
  }

  void bodies() {
    std::set<std::string> materials;
    for (const auto& m : spec_.materials) materials.insert(m.name);
    std::map<std::string, std::size_t> names;
    bool any_fluid = false;
    double estimate = 0;
    std::vector<std::size_t> well_formed;
    for (std::size_t i = 0; i < spec_.bodies.size(); ++i) {
      const BodySpec& body = spec_.bodies[i];
      const std::string at = body.json_pointer;
      any_fluid = any_fluid || body.kind == BodyKind::Fluid;
      if (has(at + "/name") && !names.emplace(body.name, i).second)
        add(at + "/name", "duplicate",
            "body name '" + body.name + "' is already used by /bodies/" +
                std::to_string(names[body.name]));
      if (has(at + "/material") && !materials.count(body.material))
        add(at + "/material", "reference", "unknown material '" + body.material + "'");
      if (has(at + "/velocity")) vec_ok(at + "/velocity");
      if (body.initial) initial_fields(body, at + "/initial");
      if (shape(body, at)) {
        estimate += estimate_particles(body, dim_, spec_.spacing);
        well_formed.push_back(i);
      }
    }
    if (!any_fluid) add("/bodies", "fluid_required", "the case needs at least one fluid body");
    // !(<=): an estimate that is NaN is refused as well.
    // The pointer names a member the case has (validation_error.hpp): max_particles where
    // the case sets it, otherwise the spacing, the member a user changes to fit the default.
    if (!(estimate <= static_cast<double>(spec_.max_particles)))
      add(has("/numerics/max_particles") ? "/numerics/max_particles" : "/spacing", "particle_cap",
          "the bodies need " + approx_count(estimate) + " particles (fluid + wall), more than max_particles = " +
              std::to_string(spec_.max_particles) + ": raise spacing or numerics.max_particles");
    else if (spec_.spacing > 0)  // within the cap, so the shapes may be filled
      for (std::size_t i : well_formed) empty_body(spec_.bodies[i]);
  }

  // A body with no particle at the case's spacing, found here rather than when the run
  // builds its scene (core/scene/fill.hpp), where it failed after it was accepted.
  void empty_body(const BodySpec& body) {
    try {
      if (!yields_no_particle(body, dim_, spec_.spacing)) return;
      add(body.json_pointer, "too_small",
          "body '" + body.name + "' is smaller than one particle spacing (" + num(spec_.spacing) +
              " m), so it holds no particle: enlarge it or lower spacing");
    } catch (const CaseError& e) {
      add(e.where(), "too_large", e.what());
    }
  }

  // Initial fields: fluid bodies only, one velocity expression per dimension, and each
  // expression compiled by the engine's own parser (core/scene/initial_fields.hpp), so a
  // case is refused with muparser's message at the expression's pointer before it runs.
  void initial_fields(const BodySpec& body, const std::string& at) {
    if (body.kind != BodyKind::Fluid) {
      add(at, "fluid_only", "initial fields apply to fluid bodies only");
      return;
    }
    if (has(at + "/velocity") && has(body.json_pointer + "/velocity"))
      add(at + "/velocity", "exclusive", "give either velocity or initial.velocity, not both");
    if (has(at + "/velocity") && !vec_ok(at + "/velocity")) return;
    try {
      InitialFields compiled(*body.initial, dim_, at);
    } catch (const CaseError& e) {
      add(e.where(), "expression", e.what());
    }
  }

  // Checks one body's shape; true when it is well formed (so its size can be estimated).
  bool shape(const BodySpec& body, const std::string& at) {
    if (const auto* box = std::get_if<BoxShape>(&body.shape)) {
      const std::string p = at + "/box";
      const bool min_ok = vec_ok(p + "/min");
      if (!vec_ok(p + "/max") || !min_ok) return false;
      bool ordered = true;
      for (int d = 0; d < dim_; ++d)
        if (!(box->min[d] < box->max[d])) {
          ordered = false;
          add(p, "bounds",
              std::string("min ") + kAxis[d] + " = " + num(box->min[d]) + " must be < max " +
                  kAxis[d] + " = " + num(box->max[d]));
        }
      if (ordered) require_inside(p, "box", box->min, box->max);
      return ordered;
    }
    if (const auto* circle = std::get_if<CircleShape>(&body.shape)) {
      const std::string p = at + "/circle";
      if (dim_ != 2) {
        add(p, "dimension", "circle bodies exist only in 2D cases");
        return false;
      }
      if (!vec_ok(p + "/center")) return false;
      const Point& c = circle->center;
      const double r = circle->radius;
      require_inside(p, "circle", {c[0] - r, c[1] - r, 0}, {c[0] + r, c[1] + r, 0});
      return true;
    }
    const auto& line = std::get<PolylineShape>(body.shape);
    const std::string p = at + "/polyline";
    if (dim_ != 2) {
      add(p, "dimension", "polyline bodies exist only in 2D cases");
      return false;
    }
    bool ok = true;
    for (std::size_t k = 0; k < line.points.size(); ++k) {
      const std::string pk = child_pointer(p + "/points", k);
      if (vec_ok(pk))
        require_inside(pk, "point", line.points[k], line.points[k]);
      else
        ok = false;
    }
    return ok;
  }

  void physics() {
    if (has("/physics/gravity")) vec_ok("/physics/gravity");
    if (has("/physics/base_shaking/sinusoid/amplitude")) vec_ok("/physics/base_shaking/sinusoid/amplitude");
    // the rheology registry is the one judge of a model's parameters
    for (const auto& m : spec_.materials) {
      if (!m.rheology) continue;
      try {
        rheology::make_model(m);
      } catch (const CaseError& e) {
        add(e.where(), "rheology", e.what());
      }
    }
    // the implicit solve is built on the Morris operator (core/physics/implicit_viscosity.hpp)
    if (spec_.viscosity_solver && spec_.viscosity_solver->method == ViscositySolver::Implicit &&
        spec_.viscosity == ViscosityForm::Stress)
      add("/numerics/viscosity_solver/method", "viscosity_form",
          "the implicit viscosity solver discretises the Morris et al. 1997 term: it needs "
          "physics.viscosity.form 'morris', not 'stress'");
    walls();
    if (spec_.density_diffusion && spec_.density != DensityMethod::Continuity)
      add("/physics/density_diffusion", "requires",
          "density diffusion acts on the continuity equation: it needs physics.density = 'continuity'");
    if (const auto& lj = spec_.walls.lennard_jones; lj && lj->n1 <= lj->n2)
      add("/physics/walls/lennard_jones", "bounds",
          "n1 = " + std::to_string(lj->n1) + " must be greater than n2 = " + std::to_string(lj->n2));
  }

  // physics.walls: a treatment that sets the wall velocity itself (core/boundary/) takes no
  // other no-slip and no implicit solve, and 'treatment' replaces 'pressure'.
  void walls() {
    if (has("/physics/walls/treatment") && has("/physics/walls/pressure"))
      add("/physics/walls/pressure", "exclusive",
          "give the wall treatment once: 'treatment' replaces 'pressure' ('extrapolated' is 'adami', 'zero' is "
          "'zero_pressure')");
    const WallTreatmentInfo& t = wall_treatment_info(spec_.walls.treatment);
    // mDBC's linear extrapolation from a ghost node up to 2 x 3.5 spacings away amplifies the
    // fluid's density noise into the wall: without density diffusion a tank at rest leaves
    // rest within a second (bench/RESULTS.md, "Wall treatments side by side"); English et al.
    // 2022 and DualSPHysics run it with delta-SPH
    if (spec_.walls.treatment == WallTreatmentKind::Mdbc && !spec_.density_diffusion)
      add("/physics/walls/treatment", "requires",
          "the 'mdbc' walls need physics.density_diffusion (e.g. {}): their ghost-node extrapolation amplifies "
          "density noise, and a tank at rest leaves rest without it");
    if (!t.sets_velocity) return;
    if (spec_.walls.no_slip == NoSlip::MorrisExtrapolation)
      add("/physics/walls/no_slip", "exclusive",
          std::string("the '") + t.name + "' walls give the viscous terms their own no-slip velocity (" + t.reference +
              "): leave no_slip out, or use treatment 'adami' with 'morris_extrapolation'");
    if (spec_.viscosity_solver && spec_.viscosity_solver->method == ViscositySolver::Implicit)
      add("/physics/walls/treatment", "viscosity_solver",
          std::string("the '") + t.name + "' walls take their velocity from the fluid's, which the implicit viscosity "
              "solve does not couple: use treatment 'adami' with no_slip 'morris_extrapolation'");
  }

  void time_step() {
    const TimeStepSpec& ts = spec_.time_step;
    if (!ts.adaptive && !(ts.fixed_dt > 0))
      add("/numerics/time_step/dt", "range", "the fixed time step must be > 0");
    // a fixed step must resolve the shaking as the adaptive one does (core/sim/simulation_setup)
    if (!ts.adaptive && ts.fixed_dt > 0 && spec_.base_shaking) {
      const bool sine = spec_.base_shaking->form == BaseShakingSpec::Form::Sinusoid;
      const double cap = shaking_step_cap(*spec_.base_shaking);
      if (ts.fixed_dt > cap)
        add("/numerics/time_step/dt", "range",
            "the fixed time step " + num(ts.fixed_dt) + " s does not resolve the base shaking: it needs dt <= " +
                num(cap) + " s (" + (sine ? "40 steps per period" : "2 steps per record sample") + ")");
    }
    if (ts.adaptive && ts.dt_min > ts.dt_max)
      add("/numerics/time_step", "bounds",
          "dt_min = " + num(ts.dt_min) + " must be <= dt_max = " + num(ts.dt_max));
  }

  // The schema's uniqueItems, done here: valijson compares every pair of items, about
  // cubic in time on a long list. A set keeps it O(n log n); the rule name stays the same.
  void unique_items(const std::string& pointer, const json& list) {
    std::map<std::string, std::size_t> first;  // item's JSON text -> its first index
    for (std::size_t j = 0; j < list.size(); ++j) {
      const std::string text = list[j].dump();
      const auto [it, fresh] = first.emplace(text, j);
      if (!fresh)
        add(child_pointer(pointer, j), "uniqueItems",
            "item " + text + " repeats " + child_pointer(pointer, it->second) + "; items must be unique");
    }
  }

  void fields(const std::string& pointer, const json& list) {
    unique_items(pointer, list);
    for (std::size_t j = 0; j < list.size(); ++j) {
      const std::string name = list[j].get<std::string>();
      if (!find_field(name))
        add(child_pointer(pointer, j), "unknown_field",
            "unknown field '" + name + "' (available: " + known_fields() + ")");
    }
  }

  void probes() {
    std::map<std::string, std::size_t> names;
    for (std::size_t i = 0; i < spec_.probes.size(); ++i) {
      const ProbeSpec& probe = spec_.probes[i];
      const std::string at = probe.json_pointer;
      if (const std::string why = link_name_problem(probe.name); !why.empty() && has(at + "/name"))
        add(at + "/name", "hdf5_name", "probe name " + json(probe.name).dump() + " " + why);
      if (!names.emplace(probe.name, i).second)
        add(at + "/name", "duplicate",
            "probe name '" + probe.name + "' is already used by /probes/" +
                std::to_string(names[probe.name]));
      const std::pair<const char*, const Point*> points[] = {
          {"position", &probe.position}, {"from", &probe.from}, {"to", &probe.to}};
      for (const auto& [member, point] : points) {
        const std::string p = at + "/" + member;
        if (has(p) && vec_ok(p)) require_inside(p, std::string("probe ") + member, *point, *point);
      }
      if (probe.kind == ProbeKind::ColumnHeight && domain_ok_ &&
          (probe.parameters["wall_x"] < spec_.domain_min[0] - tol_ || probe.parameters["wall_x"] > spec_.domain_max[0] + tol_))
        add(at + "/wall_x", "inside_domain",
            "wall_x = " + num(probe.parameters["wall_x"]) + " lies outside the domain's x range");
      if (has(at + "/fields")) fields(at + "/fields", doc_.at(json::json_pointer(at + "/fields")));
      if (probe.kind == ProbeKind::Force) force_probe(probe);
    }
  }

  // A force probe names a wall body; the implicit viscosity solve keeps its wall term out of
  // the pair loop the probe re-evaluates (core/sim/body_force.cpp), so it would miss it.
  void force_probe(const ProbeSpec& probe) {
    const std::string at = probe.json_pointer + "/body";
    if (probe.body_index < 0) {
      add(at, "reference", "no body is named '" + probe.body + "'");
      return;
    }
    if (spec_.bodies[static_cast<std::size_t>(probe.body_index)].kind != BodyKind::Wall)
      add(at, "reference", "body '" + probe.body + "' is not a wall: a force probe records the force on a wall body");
    if (spec_.viscosity_solver && spec_.viscosity_solver->method == ViscositySolver::Implicit)
      add(at, "viscosity_solver",
          "a force probe needs the explicit viscosity (numerics.viscosity_solver 'explicit'): the implicit solve's "
          "wall term is not in the pair forces the probe sums");
  }

  // site.probe names a particle probe and its slope is one the estimators take; a residual
  // strength is not read on the total pressure, and an effective-stress yield stress has a
  // water table to take the pore pressure from (issue 12 §4-5).
  void site_and_yield_stress() {
    if (has("/site/probe")) {
      const auto it = std::find_if(spec_.probes.begin(), spec_.probes.end(),
                                   [&](const ProbeSpec& p) { return p.name == spec_.site_probe; });
      if (it == spec_.probes.end())
        add("/site/probe", "reference", "no probe is named '" + spec_.site_probe + "'");
      else if (it->kind != ProbeKind::Particle)
        add("/site/probe", "reference",
            "probe '" + spec_.site_probe + "' is not a particle probe: the estimates are set beside a particle's displacement");
    }
    if (spec_.site && spec_.site->slope_percent && *spec_.site->slope_percent > 100.0 && !has("/site/slope_percent"))
      add("/site", "site_slope",
          "the slope taken from physics.slope is " + num(*spec_.site->slope_percent) +
              " %, beyond the 100 % the lateral-spread estimators take: give site.slope_percent");
    // a residual strength is a ratio of sigma'_v0: reading it on the total pressure contradicts it
    for (const auto& m : spec_.materials) {
      if (!m.rheology) continue;
      const std::string at = m.rheology->json_pointer + "/yield_stress";
      if (has(at + "/residual_strength") && has(at + "/pressure") &&
          doc_.at(json::json_pointer(at + "/pressure")) == "total")
        add(at + "/pressure", "residual_strength",
            "a residual strength S_r / sigma'_v0 is read on the effective pressure; 'total' contradicts it "
            "(leave 'pressure' out, or set 'effective')");
    }
    if (spec_.water_table) return;
    for (const auto& m : spec_.materials)
      if (m.rheology && m.rheology->yield_stress.effective)
        add(m.rheology->json_pointer + "/yield_stress", "water_table",
            "this yield stress reads the effective pressure p - u (pressure 'effective' or a residual_strength "
            "correlation, a ratio of sigma'_v0): the case needs a water_table to give the pore pressure u");
  }

  void output() {
    if (has("/output/snapshot_times")) {
      const json& times = doc_["output"]["snapshot_times"];
      if (times.is_object()) {
        // {"every": T, "from": t0}: a grid, which must start before the end and stay a case
        const double every = times["every"].get<double>(), from = times.value("from", 0.0);
        if (from > spec_.end_time)
          add("/output/snapshot_times/from", "range",
              "the first snapshot " + num(from) + " s comes after end_time = " + num(spec_.end_time) + " s");
        else if ((spec_.end_time - from) / every >= kMaxSnapshots)
          add("/output/snapshot_times/every", "range",
              "every " + num(every) + " s up to end_time = " + num(spec_.end_time) + " s is more than " +
                  num(kMaxSnapshots) + " snapshots");
      } else {
        // a time beyond end_time is not taken (a note says so): shortening end_time needs no edit
        for (std::size_t k = 0; k < times.size(); ++k)
          if (times[k].get<double>() < 0)
            add(child_pointer("/output/snapshot_times", k), "range",
                "snapshot time " + num(times[k].get<double>()) + " s is before t = 0");
      }
    }
    if (has("/output/snapshot_fields")) fields("/output/snapshot_fields", doc_["output"]["snapshot_fields"]);
  }

  const json& doc_;
  const CaseSpec& spec_;
  const int dim_;
  bool domain_ok_ = false;
  double tol_ = 0;
  std::vector<Violation> out_;
};

}  // namespace

std::vector<Violation> semantic_checks(const json& doc, const CaseSpec& spec) {
  return Checker(doc, spec).run();
}

}  // namespace liqsph::api::detail
