// The wall treatments by name, all from core/boundary/treatments.def: a new treatment is its
// file (core/boundary/<name>.cpp with make_<name><D>()), its line there, and its tests
// (CONTRIBUTING.md). The case schema's enum and description follow (api/registry_schema.cpp).
#include <stdexcept>

#include "core/boundary/wall_treatment.hpp"

namespace liqsph {

#define LIQSPH_WALL_TREATMENT(kind, name, sets_velocity, reference, summary) \
  template <int D>                                                \
  std::unique_ptr<WallTreatment<D>> make_##name();
#include "core/boundary/treatments.def"
#undef LIQSPH_WALL_TREATMENT

const std::vector<WallTreatmentInfo>& wall_treatments() {
  static const std::vector<WallTreatmentInfo> table = {
#define LIQSPH_WALL_TREATMENT(kind, name, sets_velocity, reference, summary) \
  {WallTreatmentKind::kind, #name, reference, summary, sets_velocity},
#include "core/boundary/treatments.def"
#undef LIQSPH_WALL_TREATMENT
  };
  return table;
}

const WallTreatmentInfo& wall_treatment_info(WallTreatmentKind kind) {
  for (const auto& t : wall_treatments())
    if (t.kind == kind) return t;
  throw std::logic_error("wall treatment missing from core/boundary/treatments.def");
}

std::optional<WallTreatmentKind> wall_treatment_by_name(std::string_view name) {
  for (const auto& t : wall_treatments())
    if (name == t.name) return t.kind;
  return std::nullopt;
}

WallTreatmentKind default_wall_treatment(const CaseSpec& spec) {
  const bool implicit = spec.viscosity_solver && spec.viscosity_solver->method == ViscositySolver::Implicit;
  if (spec.walls.no_slip == NoSlip::MorrisExtrapolation || implicit) return WallTreatmentKind::Adami;
  return WallTreatmentKind::GeneralizedAdami;
}

template <int D>
std::unique_ptr<WallTreatment<D>> make_wall_treatment(WallTreatmentKind kind) {
  switch (kind) {
#define LIQSPH_WALL_TREATMENT(kind, name, sets_velocity, reference, summary) \
  case WallTreatmentKind::kind:                                     \
    return make_##name<D>();
#include "core/boundary/treatments.def"
#undef LIQSPH_WALL_TREATMENT
  }
  throw std::logic_error("wall treatment missing from make_wall_treatment");
}

template std::unique_ptr<WallTreatment<2>> make_wall_treatment<2>(WallTreatmentKind);
template std::unique_ptr<WallTreatment<3>> make_wall_treatment<3>(WallTreatmentKind);

}  // namespace liqsph
