#include "api/material_mapping.hpp"

#include "api/case_mapping.hpp"
#include "api/json_members.hpp"
#include "api/json_pointer.hpp"
#include "core/error.hpp"
#include "core/rheology/residual_strength.hpp"
#include "core/rheology/rheology.hpp"
#include "core/rheology/yield_stress.hpp"

namespace liqsph::api::detail {

using nlohmann::json;
using namespace members;

YieldStressSpec map_yield_stress(const json& y) {
  YieldStressSpec out;
  if (y.is_number()) {
    out.constant = y.get<double>();
    return out;
  }
  out.constant = value_or(y, "constant", 0.0);
  out.ratio = value_or(y, "ratio", 0.0);
  out.effective = value_or<std::string>(y, "pressure", "total") == "effective";
  if (y.contains("residual_strength")) {  // S_r / sigma'_v0 (core/rheology/residual_strength.hpp)
    const json& rs = y["residual_strength"];
    if (rs.at("method").get<std::string>() == "olson_stark_2002") {
      out.ratio += rheology::olson_stark_2002_ratio(rs.at("n1_60").get<double>());
    } else {
      const auto v = value_or<std::string>(rs, "void_redistribution", "significant") == "negligible"
                         ? rheology::VoidRedistribution::Negligible
                         : rheology::VoidRedistribution::Significant;
      out.ratio += rheology::idriss_boulanger_2008_ratio(rs.at("n1_60cs").get<double>(), v,
                                                         value_or(rs, "friction_angle_deg", 30.0));
    }
    out.effective = true;
  }
  if (y.contains("slope_gradient")) {  // eqs. 4.1-4.2 (core/rheology/yield_stress.hpp)
    const double gradient = y["slope_gradient"].get<double>();
    if (y.contains("unit_weight"))
      out.constant += rheology::slope_yield_stress(gradient, y["unit_weight"].get<double>(), y.at("thickness").get<double>());
    else
      out.ratio += rheology::slope_yield_ratio(gradient);
  }
  return out;
}

RheologySpec map_rheology(const json& r, const std::string& pointer) {
  RheologySpec out;
  out.json_pointer = pointer;
  out.model = r.at("model").get<std::string>();
  // the model's own block, generically (the schema, api/registry_schema.cpp, already checked
  // types and bounds; core/rheology checks them again for cases built without JSON)
  if (const rheology::ModelEntry* entry = rheology::find_model(out.model))
    for (const params::Parameter& p : entry->parameters)
      if (auto it = r.find(std::string(p.name)); it != r.end()) out.parameters.set(p.name, it->get<double>());
  if (r.contains("yield_stress")) out.yield_stress = map_yield_stress(r["yield_stress"]);
  const json& reg = section(r, "regularisation");
  const std::string kind = value_or<std::string>(reg, "kind", "bilinear");
  out.regularisation = kind == "papanastasiou" ? Regularisation::Papanastasiou
                       : kind == "none"        ? Regularisation::None
                                               : Regularisation::Bilinear;
  out.max_viscosity = value_or(reg, "max_viscosity", 0.0);
  out.papanastasiou_exponent = value_or(reg, "exponent", 0.0);
  if (r.contains("recovery")) {
    const json& rc = r["recovery"];
    RecoverySpec rec;
    rec.critical_strain = value_or(rc, "critical_strain", rec.critical_strain);
    rec.A = rc.at("A").get<double>();
    rec.B = rc.at("B").get<double>();
    rec.C = rc.at("C").get<double>();
    rec.continuous = value_or<std::string>(rc, "law", "thesis") == "continuous";
    rec.max_viscosity = value_or(rc, "max_viscosity", 0.0);
    out.recovery = rec;
  }
  return out;
}

MaterialSpec map_material(const std::string& name, const json& m) {
  MaterialSpec out;
  out.name = name;
  out.density = m.at("density").get<double>();
  out.sound_speed = m.at("sound_speed").get<double>();
  out.gamma = value_or(m, "gamma", 7.0);
  if (m.contains("kinematic_viscosity"))
    out.dynamic_viscosity = m["kinematic_viscosity"].get<double>() * out.density;
  else
    out.dynamic_viscosity = value_or(m, "dynamic_viscosity", 0.0);
  if (m.contains("rheology")) {
    out.rheology = map_rheology(m["rheology"], "/materials/" + escape_pointer_token(name) + "/rheology");
    // the viscosity particles start with, before the first rheology update
    try {
      out.dynamic_viscosity = rheology::initial_viscosity(out);
    } catch (const CaseError&) {
      // parameters the model cannot use: semantic_checks reports them, at their pointer
    }
  }
  return out;
}

BodySpec map_body(const json& b, std::size_t index) {
  BodySpec out;
  out.json_pointer = child_pointer("/bodies", index);
  out.name = value_or<std::string>(b, "name", "body" + std::to_string(index));
  out.kind = b.at("kind").get<std::string>() == "wall" ? BodyKind::Wall : BodyKind::Fluid;
  out.material = value_or<std::string>(b, "material", "");
  out.layers = int_or(b, "layers", 1, out.json_pointer);
  if (b.contains("velocity")) out.velocity = to_point(b["velocity"]);
  if (b.contains("initial")) {
    const json& in = b["initial"];
    InitialFieldSpec fields;
    fields.velocity = string_list(in, "velocity", {});
    fields.pressure = value_or<std::string>(in, "pressure", "");
    for (const auto& [name, value] : section(in, "constants").items()) fields.constants.emplace_back(name, value.get<double>());
    out.initial = std::move(fields);
  }
  if (b.contains("box")) {
    BoxShape box;
    box.min = to_point(b["box"].at("min"));
    box.max = to_point(b["box"].at("max"));
    out.shape = box;
  } else if (b.contains("circle")) {
    const json& c = b["circle"];
    CircleShape circle;
    circle.center = to_point(c.at("center"));
    circle.radius = c.at("radius").get<double>();
    circle.filled = value_or(c, "filled", true);
    out.shape = circle;
  } else {
    const json& p = b.at("polyline");
    PolylineShape line;
    for (const auto& point : p.at("points")) line.points.push_back(to_point(point));
    line.closed = value_or(p, "closed", false);
    out.shape = line;
  }
  return out;
}

}  // namespace liqsph::api::detail
