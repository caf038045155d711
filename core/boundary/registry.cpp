// The wall treatments by name. A new treatment: its file in core/boundary/, a factory in
// treatments.hpp, one row in each table below, and the name in the schema's enum
// (schemas/case.schema.json, physics.walls.treatment; tests/api checks the two agree).
#include <stdexcept>

#include "core/boundary/treatments.hpp"

namespace liqsph {

const std::vector<WallTreatmentInfo>& wall_treatments() {
  static const std::vector<WallTreatmentInfo> table = {
      {WallTreatmentKind::Adami, "adami", "Adami, Hu & Adams 2012, eq. 27 (pressure)", false},
      {WallTreatmentKind::GeneralizedAdami, "generalized_adami", "Adami, Hu & Adams 2012, eqs. 22-23 and 27", true},
      {WallTreatmentKind::Mdbc, "mdbc", "English et al. 2022 (mDBC, no-slip)", true},
      {WallTreatmentKind::ZeroPressure, "zero_pressure", "Liu & Liu 2003 (walls at rho0, p = 0)", false},
  };
  return table;
}

const WallTreatmentInfo& wall_treatment_info(WallTreatmentKind kind) {
  for (const auto& t : wall_treatments())
    if (t.kind == kind) return t;
  throw std::logic_error("wall treatment missing from core/boundary/registry.cpp");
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

namespace {
template <int D>
class ZeroPressure : public WallTreatment<D> {};  // no pass: the walls keep rho0, p = 0
}  // namespace

template <int D>
std::unique_ptr<WallTreatment<D>> make_wall_treatment(WallTreatmentKind kind) {
  switch (kind) {
    case WallTreatmentKind::Adami: return make_adami<D>();
    case WallTreatmentKind::GeneralizedAdami: return make_generalized_adami<D>();
    case WallTreatmentKind::Mdbc: return make_mdbc<D>();
    case WallTreatmentKind::ZeroPressure: return std::make_unique<ZeroPressure<D>>();
  }
  throw std::logic_error("wall treatment missing from make_wall_treatment");
}

template std::unique_ptr<WallTreatment<2>> make_wall_treatment<2>(WallTreatmentKind);
template std::unique_ptr<WallTreatment<3>> make_wall_treatment<3>(WallTreatmentKind);

}  // namespace liqsph
