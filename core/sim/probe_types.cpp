#include "core/sim/probe_types.hpp"

#include <stdexcept>

namespace liqsph {

namespace {
const params::Parameter kLine[] = {
    {.name = "samples", .unit = "none",
     .description = "number of evenly spaced sample points including both ends (a server may allow fewer)",
     .default_value = 50, .minimum = 2, .maximum = 1e6, .integer = true},
};
const params::Parameter kColumnHeight[] = {
    {.name = "wall_x", .unit = "m", .description = "x of the wall the column stands against",
     .default_value = 0, .minimum = -1e7, .maximum = 1e7},
    {.name = "strip_width", .unit = "m",
     .description = "width of the strip [wall_x, wall_x + strip_width] searched for the top particle; 0 means 2 "
                    "spacings",
     .default_value = 0, .minimum = 0, .maximum = 1e7},
};
const ProbeTypeInfo kTypes[] = {
    {ProbeKind::Particle, "particle", {}},
    {ProbeKind::Line, "line", kLine},
    {ProbeKind::SurgeFront, "surge_front", {}},
    {ProbeKind::ColumnHeight, "column_height", kColumnHeight},
    {ProbeKind::Force, "force", {}},
};
}  // namespace

std::span<const ProbeTypeInfo> probe_types() { return kTypes; }

const ProbeTypeInfo& probe_type(ProbeKind kind) {
  for (const ProbeTypeInfo& t : kTypes)
    if (t.kind == kind) return t;
  throw std::logic_error("probe kind missing from core/sim/probe_types.cpp");
}

const ProbeTypeInfo* probe_type_by_name(std::string_view name) {
  for (const ProbeTypeInfo& t : kTypes)
    if (t.name == name) return &t;
  return nullptr;
}

}  // namespace liqsph
