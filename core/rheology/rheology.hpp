#pragma once
// Constitutive laws of the fluid: a model maps a particle's shear rate, pressure and
// accumulated strain to the effective viscosity that the momentum equation uses (the
// "equivalent Newtonian" idea of thesis §3.3.2, eq. 3.25). Models are looked up by name.
//
// A new model is one file, one registration line and one test (CONTRIBUTING.md): the file
// (core/rheology/<name>.cpp, pseudo_plastic.cpp is the short example) holds the law, its
// parameter block and its ModelEntry; the line is LIQSPH_RHEOLOGY(<name>) in models.def;
// the test holds the law to a closed form. The case schema's members for it, the JSON
// mapping and the bounds checks all follow from the block (api/registry_schema.cpp,
// api/case_mapping.cpp), so neither api/ nor schemas/ is edited.
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/case_spec.hpp"
#include "core/params/parameter_block.hpp"

namespace liqsph::rheology {

// What a model may depend on, per particle and per step.
struct RheologyPoint {
  double shear_rate = 0.0;  // gamma-dot = sqrt(1/2 e:e), eq. 3.26, 1/s
  double pressure = 0.0;    // SPH pressure (eq. 3.23), Pa
  double strain = 0.0;      // accumulated strain invariant gamma = sqrt(1/2 eps:eps), eq. 4.3
  double pore_pressure = 0.0;  // hydrostatic u below the water table, Pa (0 without one)
};

// What a law gives for one particle, computed in one go (the yield stress enters both the
// viscosity and the rigid-branch test).
struct RheologyState {
  double viscosity = 0.0;     // effective (secant) viscosity tau / gamma-dot, Pa s; finite
  double yield_stress = 0.0;  // tau_min at this pressure, Pa (0 for laws without one)
  bool rigid = false;         // the regularisation holds mu_eff on its rigid (capped) branch
};

class RheologyModel {
 public:
  virtual ~RheologyModel() = default;
  virtual RheologyState evaluate(const RheologyPoint& q) const = 0;
  virtual bool has_yield_stress() const { return false; }
  // True when the law reads the accumulated strain (recovery of rigidity).
  virtual bool needs_strain() const { return false; }
  // The largest viscosity the law can return, Pa s (infinity when unbounded).
  virtual double viscosity_cap() const { return std::numeric_limits<double>::infinity(); }
  // The viscosity particles start with, before the first rheology update, Pa s.
  virtual double initial_viscosity() const = 0;
  // The viscosity at rest that bounds an explicit viscous step before a run, Pa s (a Bingham
  // fluid at rest sits on its bilinear cap; a pseudo-plastic one at eta0).
  virtual double viscosity_at_rest() const { return initial_viscosity(); }
  // Short description for the module list, e.g. "bingham[bilinear,yield=pressure]".
  virtual std::string describe() const = 0;

  // Conveniences over evaluate().
  double viscosity(const RheologyPoint& q) const { return evaluate(q).viscosity; }
  double yield_stress(double pressure) const { return evaluate({0.0, pressure, 0.0}).yield_stress; }
  bool on_rigid_branch(const RheologyPoint& q) const { return evaluate(q).rigid; }
};

// Whether a model takes one of the blocks models share (RheologySpec: yield_stress,
// regularisation, recovery). What it does not take, a case may not give.
enum class Takes { No, Optional, Required };

struct SharedBlocks {
  Takes yield_stress = Takes::No;    // tau_min, eqs. 4.1-4.2 (yield_stress.hpp)
  Takes regularisation = Takes::No;  // how mu_eff stays finite at rest
  Takes recovery = Takes::No;        // recovery of rigidity, eq. 4.4 (recovery_law.hpp)
};

// What a model registers: everything api/ needs to read it from a case and describe it in
// the schema, and the factory that builds it from resolved parameter values.
struct ModelEntry {
  std::string_view name;     // as a case's rheology.model spells it
  std::string_view summary;  // the law in one line, with its equation, for the schema
  params::Block parameters;  // the model's own scalars
  SharedBlocks shared;
  std::unique_ptr<RheologyModel> (*make)(const MaterialSpec& material, const params::Values& values);
};

// Every model, in models.def's order.
std::span<const ModelEntry> models();
const ModelEntry* find_model(std::string_view name);
std::vector<std::string> model_names();

// Builds the model a material names: resolves its parameters against the model's block.
// Throws CaseError (with the rheology's JSON pointer) for an unknown model or parameters it
// cannot use.
std::unique_ptr<RheologyModel> make_model(const MaterialSpec& material);

// The viscosities a material has before its first rheology update (initial) and at rest (the
// bound on an explicit viscous step), Pa s: its dynamic_viscosity without a rheology.
double initial_viscosity(const MaterialSpec& material);
double viscosity_at_rest(const MaterialSpec& material);

}  // namespace liqsph::rheology
