#pragma once
// The wall treatments by name (issue 13 §1): what a case's physics.walls.treatment selects.
// Each is one file in core/boundary/ (the table in core/boundary/registry.cpp names it);
// this header is the light part that core/case_spec.hpp and api/ need.
#include <optional>
#include <string_view>
#include <vector>

namespace liqsph {

enum class WallTreatmentKind {
  Adami,             // extrapolated pressure (Adami, Hu & Adams 2012, eq. 27); velocity per no_slip
  GeneralizedAdami,  // and the extrapolated no-slip velocity (Adami et al. 2012, eqs. 22-23)
  Mdbc,              // modified dynamic boundary (English et al. 2022), no-slip at the ghost node
  ZeroPressure,      // walls at rest with rho0 and p = 0 (Liu & Liu 2003, the thesis's code)
};

struct WallTreatmentInfo {
  WallTreatmentKind kind;
  const char* name;       // as physics.walls.treatment spells it
  const char* reference;  // the paper it follows
  bool sets_velocity;     // the treatment itself gives the wall velocity the viscous terms see
};

// Every treatment, in the order the schema lists them.
const std::vector<WallTreatmentInfo>& wall_treatments();
const WallTreatmentInfo& wall_treatment_info(WallTreatmentKind kind);
std::optional<WallTreatmentKind> wall_treatment_by_name(std::string_view name);

// The treatment of a case that names none: generalized_adami (bench/RESULTS.md, "Wall
// treatments side by side": as still at rest as adami, and no-slip without a parameter to
// choose), unless the case asks for what a treatment that sets its own wall velocity does not
// take, Morris's no-slip or the implicit viscosity solve: then adami.
struct CaseSpec;
WallTreatmentKind default_wall_treatment(const CaseSpec& spec);

}  // namespace liqsph
