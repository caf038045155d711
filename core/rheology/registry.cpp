// Run-time selection of rheology models by name (think OpenFOAM's viscosityModel or
// LAMMPS pair styles): one line per model.
#include <utility>

#include "core/error.hpp"
#include "core/rheology/models.hpp"

namespace liqsph::rheology {

namespace {
using Factory = std::unique_ptr<RheologyModel> (*)(const MaterialSpec&);
const std::pair<const char*, Factory> kModels[] = {
    {"newtonian", make_newtonian},
    {"bingham", make_bingham},
    {"pseudo_plastic", make_pseudo_plastic},
};
}  // namespace

std::vector<std::string> model_names() {
  std::vector<std::string> names;
  for (const auto& [name, factory] : kModels) names.emplace_back(name);
  return names;
}

std::unique_ptr<RheologyModel> make_model(const MaterialSpec& material) {
  const std::string name = material.rheology ? material.rheology->model : "newtonian";
  for (const auto& [known, factory] : kModels)
    if (name == known) return factory(material);
  std::string list;
  for (const auto& n : model_names()) list += (list.empty() ? "" : ", ") + n;
  throw CaseError(material.rheology ? material.rheology->json_pointer + "/model" : "",
                  "unknown rheology model '" + name + "' (known: " + list + ")");
}

}  // namespace liqsph::rheology
