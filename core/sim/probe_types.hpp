#pragma once
// The probe types by name, each with the parameter block of its numeric members (issue 13 §3):
// what a case's probes[].type selects. api/ reads a block by name and writes it into the case
// schema (api/registry_schema.cpp); core/sim/probes.cpp reads the resolved values. A probe's
// members that are not numbers (position, from/to, fields, body) stay in ProbeSpec and the
// schema by hand.
#include <span>
#include <string_view>

#include "core/case_spec.hpp"
#include "core/params/parameter_block.hpp"

namespace liqsph {

struct ProbeTypeInfo {
  ProbeKind kind;
  std::string_view name;     // as probes[].type spells it
  params::Block parameters;  // its numeric members
};

// Every type, in the order the schema lists them.
std::span<const ProbeTypeInfo> probe_types();
const ProbeTypeInfo& probe_type(ProbeKind kind);
const ProbeTypeInfo* probe_type_by_name(std::string_view name);

}  // namespace liqsph
