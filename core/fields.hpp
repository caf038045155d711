#pragma once
// Names and units of the per-particle quantities that probes and snapshots can record.
// The case parser checks requested fields against this list; a module that computes a new
// quantity adds it here (and fills it in Simulation::field()).
#include <string>
#include <string_view>
#include <vector>

namespace liqsph {

struct FieldInfo {
  std::string_view name;
  std::string_view unit;
  bool vector;  // one component per dimension (snapshots store positions-like N x 3)
};

inline const std::vector<FieldInfo>& available_fields() {
  static const std::vector<FieldInfo> fields = {
      {"position", "m", true},
      {"velocity", "m/s", true},
      {"displacement", "m", true},
      {"acceleration", "m/s^2", true},
      {"density", "kg/m^3", false},
      {"pressure", "Pa", false},
      {"mass", "kg", false},
      {"kind", "1 (0 fluid, 1 wall)", false},
      {"id", "1", false},
  };
  return fields;
}

inline const FieldInfo* find_field(std::string_view name) {
  for (const auto& f : available_fields())
    if (f.name == name) return &f;
  return nullptr;
}

}  // namespace liqsph
