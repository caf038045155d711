#pragma once
// The wall treatments by name (issue 13 §1): what a case's physics.walls.treatment selects.
// Each is one file in core/boundary/ and one line in core/boundary/treatments.def; this
// header is the light part that core/case_spec.hpp and api/ need.
#include <optional>
#include <string_view>
#include <vector>

namespace liqsph {

// One value per line of core/boundary/treatments.def.
enum class WallTreatmentKind {
#define LIQSPH_WALL_TREATMENT(kind, name, sets_velocity, reference, summary) kind,
#include "core/boundary/treatments.def"
#undef LIQSPH_WALL_TREATMENT
};

struct WallTreatmentInfo {
  WallTreatmentKind kind;
  const char* name;       // as physics.walls.treatment spells it
  const char* reference;  // the paper it follows
  const char* summary;    // what it does, as the case schema describes it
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
