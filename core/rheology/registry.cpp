// Run-time selection of rheology models by name (think OpenFOAM's viscosityModel or LAMMPS
// pair styles). The list is models.def: one line per model.
#include "core/error.hpp"
#include "core/rheology/rheology.hpp"

namespace liqsph::rheology {

#define LIQSPH_RHEOLOGY(name) const ModelEntry& name##_model();
#include "core/rheology/models.def"
#undef LIQSPH_RHEOLOGY

std::span<const ModelEntry> models() {
  static const std::vector<ModelEntry> table = {
#define LIQSPH_RHEOLOGY(name) name##_model(),
#include "core/rheology/models.def"
#undef LIQSPH_RHEOLOGY
  };
  return table;
}

const ModelEntry* find_model(std::string_view name) {
  for (const ModelEntry& m : models())
    if (m.name == name) return &m;
  return nullptr;
}

std::vector<std::string> model_names() {
  std::vector<std::string> names;
  for (const ModelEntry& m : models()) names.emplace_back(m.name);
  return names;
}

std::unique_ptr<RheologyModel> make_model(const MaterialSpec& material) {
  const std::string name = material.rheology ? material.rheology->model : "newtonian";
  const ModelEntry* entry = find_model(name);
  if (!entry) {
    std::string list;
    for (const auto& n : model_names()) list += (list.empty() ? "" : ", ") + n;
    throw CaseError(material.rheology ? material.rheology->json_pointer + "/model" : "",
                    "unknown rheology model '" + name + "' (known: " + list + ")");
  }
  const params::Values given = material.rheology ? material.rheology->parameters : params::Values{};
  const std::string at = material.rheology ? material.rheology->json_pointer : "";
  return entry->make(material, params::resolve(entry->parameters, given, at));
}

double initial_viscosity(const MaterialSpec& material) {
  return material.rheology ? make_model(material)->initial_viscosity() : material.dynamic_viscosity;
}

double viscosity_at_rest(const MaterialSpec& material) {
  return material.rheology ? make_model(material)->viscosity_at_rest() : material.dynamic_viscosity;
}

}  // namespace liqsph::rheology
