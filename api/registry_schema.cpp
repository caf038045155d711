#include "api/registry_schema.hpp"

#include <cmath>
#include <iterator>
#include <stdexcept>
#include <string>

#include "core/boundary/wall_treatment_kind.hpp"
#include "core/rheology/rheology.hpp"
#include "core/sim/probe_types.hpp"

namespace liqsph::api::detail {

using nlohmann::ordered_json;

namespace {

// One parameter as a schema member, in the house style: "<owner>: <what>. Unit: <u>.
// Required for <owner>, <bounds>." or "Default: <v>, <bounds>." (tests/api checks the style).
ordered_json parameter_schema(const params::Parameter& p, std::string_view owner) {
  ordered_json s;
  std::string d = std::string(owner) + ": " + std::string(p.description) + ". Unit: " + std::string(p.unit) + ". ";
  d += p.required() ? "Required for " + std::string(owner) : "Default: " + params::format_number(p.default_value);
  const std::string bounds = params::describe_bounds(p);
  d += std::string(p.integer ? ", integer" : "") + (bounds.empty() ? "" : ", " + bounds) + ".";
  s["description"] = d;
  if (!p.required()) {
    if (p.integer)
      s["default"] = static_cast<long long>(p.default_value);
    else
      s["default"] = p.default_value;
  }
  s["type"] = p.integer ? "integer" : "number";
  if (std::isfinite(p.minimum)) s[p.exclusive_minimum ? "exclusiveMinimum" : "minimum"] = p.minimum;
  if (std::isfinite(p.maximum)) s["maximum"] = p.maximum;
  return s;
}

// Whether model m takes shared block i (the order of `kSharedBlocks`).
const char* const kSharedBlocks[] = {"yield_stress", "regularisation", "recovery"};
rheology::Takes takes_block(const rheology::ModelEntry& m, std::size_t i) {
  const rheology::Takes takes[] = {m.shared.yield_stress, m.shared.regularisation, m.shared.recovery};
  return takes[i];
}

bool same_parameter(const params::Parameter& a, const params::Parameter& b) {
  auto eq = [](double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); };
  return a.unit == b.unit && eq(a.default_value, b.default_value) && a.minimum == b.minimum &&
         a.maximum == b.maximum && a.exclusive_minimum == b.exclusive_minimum && a.integer == b.integer;
}

void complete_rheology(ordered_json& schema) {
  ordered_json& r = schema.at("definitions").at("rheology");
  ordered_json& props = r.at("properties");
  const std::vector<std::string> shared(std::begin(kSharedBlocks), std::end(kSharedBlocks));
  for (const auto& name : shared)
    if (!props.contains(name)) throw std::logic_error("the case schema's rheology lacks the shared block " + name);

  ordered_json names = ordered_json::array();
  std::string summary;
  ordered_json conditions = ordered_json::array();
  std::vector<const params::Parameter*> declared;
  for (const rheology::ModelEntry& m : rheology::models()) {
    names.push_back(m.name);
    summary += std::string(summary.empty() ? " Models: '" : "; '") + std::string(m.name) + "' (" +
               std::string(m.summary) + ")";
    ordered_json required = ordered_json::array();
    ordered_json admitted = ordered_json::object();
    admitted["model"] = true;
    for (const params::Parameter& p : m.parameters) {
      admitted[std::string(p.name)] = true;
      if (p.required()) required.push_back(p.name);
      const params::Parameter* earlier = nullptr;
      for (const params::Parameter* q : declared)
        if (q->name == p.name) earlier = q;
      if (earlier && !same_parameter(*earlier, p))
        throw std::logic_error("rheology parameter '" + std::string(p.name) + "' is declared twice, differently");
      if (!earlier) {
        declared.push_back(&p);
        props[std::string(p.name)] = parameter_schema(p, m.name);
      }
    }
    for (std::size_t i = 0; i < shared.size(); ++i) {
      if (takes_block(m, i) == rheology::Takes::No) continue;
      admitted[shared[i]] = true;
      if (takes_block(m, i) == rheology::Takes::Required) required.push_back(shared[i]);
    }
    ordered_json cond;
    cond["if"] = {{"required", {"model"}}, {"properties", {{"model", {{"const", m.name}}}}}};
    cond["then"] = {{"required", required}, {"additionalProperties", false}, {"properties", admitted}};
    conditions.push_back(cond);
  }
  // which models take each shared block, from their entries
  for (std::size_t i = 0; i < shared.size(); ++i) {
    std::string takers;
    for (const rheology::ModelEntry& m : rheology::models()) {
      if (takes_block(m, i) == rheology::Takes::No) continue;
      takers += std::string(takers.empty() ? "" : ", ") + "'" + std::string(m.name) + "'" +
                (takes_block(m, i) == rheology::Takes::Required ? " (required)" : "");
    }
    ordered_json& block = props.at(shared[i]);
    block["description"] = block.at("description").get<std::string>() + " Taken by: " + takers + ".";
  }
  props.at("model")["enum"] = names;
  r["description"] = r.at("description").get<std::string>() + summary + ".";
  r["allOf"] = conditions;
}

void complete_wall_treatments(ordered_json& schema) {
  ordered_json& t = schema.at("properties").at("physics").at("properties").at("walls").at("properties").at("treatment");
  ordered_json names = ordered_json::array();
  std::string list, own_velocity;
  for (const WallTreatmentInfo& w : wall_treatments()) {
    names.push_back(w.name);
    list += std::string(list.empty() ? "" : "; ") + "'" + w.name + "' (" + w.summary + ")";
    if (w.sets_velocity) own_velocity += std::string(own_velocity.empty() ? "'" : ", '") + w.name + "'";
  }
  std::string d = "Treatments: " + list + ".";
  if (!own_velocity.empty())
    d += " " + own_velocity + " set the wall velocity themselves: not with no_slip 'morris_extrapolation' or the "
         "implicit viscosity solve.";
  t["description"] = t.at("description").get<std::string>() + " " + d;
  t["enum"] = names;
}

// definitions/probe: the type enum and each type's numeric members, added to the clause that
// lists what the type admits (core/sim/probe_types.cpp).
void complete_probes(ordered_json& schema) {
  ordered_json& probe = schema.at("definitions").at("probe");
  ordered_json& props = probe.at("properties");
  ordered_json names = ordered_json::array();
  std::vector<const params::Parameter*> declared;
  for (const ProbeTypeInfo& type : probe_types()) {
    names.push_back(type.name);
    if (type.parameters.empty()) continue;
    ordered_json* admitted = nullptr;
    for (ordered_json& clause : probe.at("allOf"))
      if (clause.at("if").at("properties").at("type").value("const", "") == type.name)
        admitted = &clause.at("then").at("properties");
    if (!admitted)
      throw std::logic_error("the case schema has no clause for probe type " + std::string(type.name));
    for (const params::Parameter& p : type.parameters) {
      (*admitted)[std::string(p.name)] = true;
      for (const params::Parameter* q : declared)
        if (q->name == p.name && !same_parameter(*q, p))
          throw std::logic_error("probe parameter '" + std::string(p.name) + "' is declared twice, differently");
      declared.push_back(&p);
      props[std::string(p.name)] = parameter_schema(p, type.name);
    }
  }
  props.at("type")["enum"] = names;
}

}  // namespace

void complete_schema_from_registries(ordered_json& schema) {
  complete_rheology(schema);
  complete_wall_treatments(schema);
  complete_probes(schema);
}

}  // namespace liqsph::api::detail
