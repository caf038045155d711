#include "api/study_spec.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <set>

#include "api/case_parser.hpp"
#include "api/json_parse.hpp"
#include "api/schema_validator.hpp"
#include "api/study_refine.hpp"
#include "api/validation_error.hpp"
#include "core/error.hpp"
#include "core/sim/probes.hpp"
#include "core/studies/scene_estimate.hpp"

namespace liqsph::api {

using nlohmann::json;

namespace {

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string show(const json& v) { return v.is_number_float() ? fmt(v.get<double>()) : v.dump(); }

// The base's violations as violations of the study: their pointers under "/base".
std::vector<Violation> under_base(const std::vector<Violation>& in, const std::string& prefix) {
  std::vector<Violation> out;
  for (const Violation& v : in) out.push_back({"/base" + v.pointer, v.rule, prefix + v.message});
  return out;
}

studies::Reduction reduction_of(const std::string& s) {
  if (s == "max") return studies::Reduction::Max;
  if (s == "min") return studies::Reduction::Min;
  if (s == "time_of_max") return studies::Reduction::TimeOfMax;
  if (s == "at_time") return studies::Reduction::AtTime;
  return studies::Reduction::Final;
}

// The parent of every array index on `pointer`'s way must hold it: nlohmann would pad the
// array with nulls instead. "" when it does, else what is out of range.
std::string index_out_of_range(const json& doc, const std::string& pointer) {
  const json* at = &doc;
  std::string path;
  std::size_t i = 1;
  while (i <= pointer.size()) {
    const std::size_t next = std::min(pointer.find('/', i), pointer.size());
    const std::string token = pointer.substr(i, next - i);
    if (at->is_array()) {
      const bool number = !token.empty() && token.find_first_not_of("0123456789") == std::string::npos;
      if (!number || std::stoull(token) >= at->size())
        return "'" + token + "' is not an index of " + (path.empty() ? "the case" : path) + ", which has " +
               std::to_string(at->size()) + " items";
      at = &(*at)[std::stoull(token)];
    } else if (at->is_object()) {
      std::string key;  // RFC 6901 unescaping
      for (std::size_t k = 0; k < token.size(); ++k)
        key += token[k] == '~' && k + 1 < token.size() ? (token[++k] == '1' ? '/' : '~') : token[k];
      if (!at->contains(key)) return "";  // created: the case schema then says whether it may be
      at = &(*at)[key];
    } else {
      return "";  // the case schema will say what is wrong
    }
    path += "/" + token;
    i = next + 1;
  }
  return "";
}

// Fields a reference error reads from the last snapshot.
std::vector<std::string> reference_fields(studies::Reference r) {
  if (r == studies::Reference::Hydrostatic) return {"pressure", "kind"};
  if (studies::reference_uses_snapshot(r)) return {"velocity", "kind"};
  return {};
}

}  // namespace

const std::string& study_schema_text() {
  static const std::string text = detail::embedded_study_schema();
  return text;
}

std::string describe_axis_values(const json& axis_values) {
  std::string out;
  for (auto it = axis_values.begin(); it != axis_values.end(); ++it)
    out += (out.empty() ? "" : ", ") + it.key() + " = " + show(it.value());
  return out;
}

std::vector<std::size_t> Study::run_order() const {
  std::vector<std::size_t> order(members.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return members[a].estimated_particle_steps < members[b].estimated_particle_steps;
  });
  return order;
}

std::optional<std::size_t> Study::refine_axis() const {
  for (std::size_t a = 0; a < axes.size(); ++a)
    if (axes[a].refine) return a;
  return std::nullopt;
}

Study parse_study(const std::string& json_text, const CaseResolver& resolve, const StudyLimits& limits) {
  return parse_study(parse_json_text(json_text, kMaxDocumentDepth, "a study nests about 10"), resolve, limits);
}

Study parse_study(const json& doc, const CaseResolver& resolve, const StudyLimits& limits) {
  if (auto v = detail::validate_study_schema(doc); !v.empty()) throw ValidationError(std::move(v));
  Study study;
  std::vector<Violation> problems;

  // the base case
  if (doc["base"].is_string()) {
    const std::string name = doc["base"].get<std::string>();
    auto found = resolve ? resolve(name) : std::nullopt;
    if (!found) throw ValidationError({{"/base", "reference", "no shipped case is called '" + name + "'"}});
    study.base = std::move(*found);
  } else {
    study.base = doc["base"];
  }
  CaseSpec base;
  try {
    base = parse_case(study.base);
  } catch (const ValidationError& e) {
    throw ValidationError(under_base(e.violations(), "the base case: "));
  }
  study.name = doc.value("name", base.name + "-study");
  study.description = doc.value("description", std::string());
  study.zip = doc.value("combine", std::string("grid")) == "zip";

  // the axes
  std::set<std::string> names;
  const json& axes = doc["axes"];
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const json& ax = axes[a];
    const std::string at = "/axes/" + std::to_string(a);
    StudyAxis axis;
    if (ax.contains("refine")) {
      const json& r = ax["refine"];
      RefineAxis ref;
      ref.levels = r["levels"].get<int>();
      ref.ratio = r.value("ratio", 1.4142);
      ref.base_is_finest = r.value("base_level", std::string("coarsest")) == "finest";
      if (r.contains("time_step_exponent") && r["time_step_exponent"].is_number())
        ref.time_step_exponent = r["time_step_exponent"].get<int>();
      axis.refine = ref;
      axis.name = ax.value("name", std::string("spacing"));
      if (study.refine_axis())
        problems.push_back({at, "duplicate", "a study has at most one refine axis (the first is /axes/" +
                                                 std::to_string(*study.refine_axis()) + ")"});
    } else {
      axis.pointer = ax["pointer"].get<std::string>();
      axis.values = ax["values"].get<std::vector<json>>();
      axis.name = ax.value("name", axis.pointer);
      try {
        (void)json::json_pointer(axis.pointer);
      } catch (const json::exception& e) {
        problems.push_back({at + "/pointer", "pointer", "'" + axis.pointer + "' is not a JSON pointer: " + e.what()});
      }
    }
    if (!names.insert(axis.name).second)
      problems.push_back({at + "/name", "duplicate", "two axes are called '" + axis.name + "'"});
    study.axes.push_back(std::move(axis));
  }
  std::size_t count = study.zip ? study.axes[0].size() : 1;
  for (std::size_t a = 0; a < study.axes.size(); ++a) {
    if (study.zip && study.axes[a].size() != count)
      problems.push_back({"/axes/" + std::to_string(a), "zip", "'zip' needs every axis to have " +
                                                               std::to_string(count) + " values (this one has " +
                                                               std::to_string(study.axes[a].size()) + ")"});
    if (!study.zip) count = count * study.axes[a].size();
    if (count > limits.max_members) break;
  }
  if (count > limits.max_members)
    problems.push_back({"/axes", "limit", "the axes make more than " + std::to_string(limits.max_members) +
                                              " members, the most this server runs in one study"});

  // the quantities of interest: the study's, else the base case's defaults (a shipped case
  // names what an engineer looks at first), checked as the study's own would be
  std::set<std::string> probe_names;
  for (const ProbeSpec& p : base.probes) probe_names.insert(p.name);
  json quantities;
  std::string q_prefix = "/quantities/";
  if (doc.contains("quantities")) {
    quantities = doc["quantities"];
  } else if (study.base.contains("quantities")) {
    json with = doc;
    with["quantities"] = study.base["quantities"];
    auto v = detail::validate_study_schema(with);
    for (auto& x : v)
      if (x.pointer.rfind("/quantities", 0) == 0) x.pointer = "/base" + x.pointer;
    if (!v.empty()) throw ValidationError(std::move(v));
    quantities = study.base["quantities"];
    q_prefix = "/base/quantities/";
  }
  if (!quantities.is_null()) {
    std::set<std::string> qnames;
    for (std::size_t q = 0; q < quantities.size(); ++q) {
      const json& j = quantities[q];
      const std::string at = q_prefix + std::to_string(q);
      studies::QuantitySpec s;
      s.name = j["name"].get<std::string>();
      if (!qnames.insert(s.name).second) problems.push_back({at + "/name", "duplicate", "two quantities are called '" + s.name + "'"});
      if (j.contains("reference")) {
        const std::string r = j["reference"].get<std::string>();
        s.reference = studies::reference_from_name(r).value_or(studies::Reference::Hydrostatic);  // the schema allows no other
        if (j.contains("probe")) problems.push_back({at, "exclusive", "give 'probe' or 'reference', not both"});
        if (j.contains("reduction"))
          problems.push_back({at + "/reduction", "exclusive",
                              "a reference is compared at one snapshot: give 'time' (the snapshot nearest it) or nothing (the last)"});
        if (j.contains("time")) {
          if (!studies::reference_uses_snapshot(s.reference))
            problems.push_back({at + "/time", "exclusive", "'" + r + "' is compared over the whole run, not at a time"});
          s.reduction = studies::Reduction::AtTime;
          s.time = j["time"].get<double>();
        }
      } else if (!j.contains("probe")) {
        problems.push_back({at, "required", "needs 'probe' (a probe of the case) or 'reference'"});
      } else {
        s.probe = j["probe"].get<std::string>();
        if (!probe_names.count(s.probe))
          problems.push_back({at + "/probe", "reference", "the base case has no probe '" + s.probe + "'"});
        s.field = j.value("field", std::string());
        if (j.contains("component")) {
          if (j["component"].is_string()) s.norm = true;
          else s.component = j["component"].get<int>();
        }
        s.reduction = reduction_of(j.value("reduction", std::string("final")));
        if (s.reduction == studies::Reduction::AtTime) {
          if (!j.contains("time")) problems.push_back({at, "required", "'at_time' needs 'time'"});
          else s.time = j["time"].get<double>();
        }
      }
      study.quantities.push_back(s);
    }
  } else {
    for (const ProbeSpec& p : base.probes) {
      studies::QuantitySpec s;
      s.name = p.name;
      s.probe = p.name;
      study.quantities.push_back(s);
    }
  }
  if (!problems.empty()) throw ValidationError(std::move(problems));

  // the members
  std::vector<std::string> extra_fields;
  for (const auto& q : study.quantities)
    for (const auto& f : reference_fields(q.reference)) extra_fields.push_back(f);
  for (std::size_t m = 0; m < count; ++m) {
    StudyMember member;
    member.index = m;
    member.axis_values = json::object();
    std::vector<std::size_t> at(study.axes.size());
    std::size_t rest = m;
    for (std::size_t a = study.axes.size(); a-- > 0;) {
      at[a] = study.zip ? m : rest % study.axes[a].size();
      if (!study.zip) rest /= study.axes[a].size();
    }
    json doc_m = study.base;
    // the refinement first, so that a pointer axis can still set what it scaled
    if (const auto r = study.refine_axis()) {
      const RefineAxis& ref = *study.axes[*r].refine;
      const int k = static_cast<int>(at[*r]);  // levels listed coarse to fine
      const int steps_from_base = ref.base_is_finest ? (ref.levels - 1 - k) : -k;
      const RefinedCase rc = refine_case(study.base, base, std::pow(ref.ratio, steps_from_base), ref.time_step_exponent);
      doc_m = rc.doc;
      member.axis_values[study.axes[*r].name] = rc.spacing;
      member.notes = rc.notes;
    }
    std::vector<Violation> member_problems;
    for (std::size_t a = 0; a < study.axes.size(); ++a) {
      const StudyAxis& axis = study.axes[a];
      if (axis.refine) continue;
      const json& value = axis.values[at[a]];
      member.axis_values[axis.name] = value;
      if (const auto why = index_out_of_range(doc_m, axis.pointer); !why.empty()) {
        member_problems.push_back({"/axes/" + std::to_string(a) + "/pointer", "pointer", "cannot set " + axis.pointer + ": " + why});
        continue;
      }
      try {
        doc_m[json::json_pointer(axis.pointer)] = value;
      } catch (const json::exception& e) {
        member_problems.push_back({"/axes/" + std::to_string(a) + "/pointer", "pointer",
                                   "cannot set " + axis.pointer + " in the case: " + e.what()});
      }
    }
    const std::string who = "member " + std::to_string(m) + " (" + describe_axis_values(member.axis_values) + "): ";
    if (!member_problems.empty()) {
      for (auto& v : member_problems) v.message = who + v.message;
      problems.insert(problems.end(), member_problems.begin(), member_problems.end());
      continue;
    }
    try {
      member.spec = parse_case(doc_m);
      if (!extra_fields.empty()) {
        // a reference error reads the last snapshot: make sure there is one at the end
        json& out = doc_m["output"];
        json& times = out["snapshot_times"];
        if (!times.is_object()) {  // an {"every": T} grid ends at end_time already
          if (!times.is_array()) times = json::array();
          bool has_end = false;
          for (const json& t : times) has_end |= std::abs(t.get<double>() - member.spec.end_time) < 1e-12;
          if (!has_end) times.push_back(member.spec.end_time);
        }
        if (out.contains("snapshot_fields")) {
          for (const auto& f : extra_fields)
            if (std::find(out["snapshot_fields"].begin(), out["snapshot_fields"].end(), json(f)) == out["snapshot_fields"].end())
              out["snapshot_fields"].push_back(f);
        }
        member.spec = parse_case(doc_m);
      }
    } catch (const ValidationError& e) {
      auto v = under_base(e.violations(), who);
      problems.insert(problems.end(), v.begin(), v.end());
      continue;
    }
    for (std::size_t q = 0; q < study.quantities.size(); ++q) {
      const studies::QuantitySpec& qs = study.quantities[q];
      const std::string at_q = q_prefix + std::to_string(q);
      if (qs.reduction == studies::Reduction::AtTime && qs.reference != studies::Reference::None) {
        const auto& st = member.spec.output.snapshot_times;
        if (std::none_of(st.begin(), st.end(), [&](double t) { return std::abs(t - qs.time) <= 1e-9 * std::max(1.0, t); }))
          problems.push_back({at_q + "/time", "reference", who + "no snapshot at " + fmt(qs.time) +
                                                             " s: a reference is compared at a snapshot (output.snapshot_times)"});
      } else if (qs.reduction == studies::Reduction::AtTime && qs.time > member.spec.end_time)
        problems.push_back({at_q + "/time", "range", who + "'at_time' " + fmt(qs.time) + " s lies beyond the end time " +
                                                        fmt(member.spec.end_time) + " s"});
      if (qs.reference == studies::Reference::None && !qs.field.empty())
        for (const ProbeSpec& p : member.spec.probes)
          if (p.name == qs.probe && (p.kind == ProbeKind::Particle || p.kind == ProbeKind::Line) &&
              std::find(p.fields.begin(), p.fields.end(), qs.field) == p.fields.end())
            problems.push_back({at_q + "/field", "reference", who + "probe '" + qs.probe + "' records no '" + qs.field + "'"});
      if (qs.reference == studies::Reference::None && !qs.norm)  // the component the recorder will read
        for (const ProbeSpec& p : member.spec.probes) {
          if (p.name != qs.probe) continue;
          std::vector<ProbeQuantity> recorded;
          try {
            recorded = probe_quantities(p, member.spec.dimension);
          } catch (const CaseError&) {
            break;  // a field the case parser names
          }
          const auto it = std::find_if(recorded.begin(), recorded.end(), [&](const ProbeQuantity& pq) {
            return qs.field.empty() || pq.name == qs.field;
          });
          if (it != recorded.end() && qs.component >= it->width)
            problems.push_back({at_q + "/component", "range",
                                who + "component " + std::to_string(qs.component) + " is beyond the " +
                                    std::to_string(it->width) + " of probe '" + qs.probe + "'" +
                                    (qs.field.empty() ? std::string() : " '" + it->name + "'") +
                                    " (0 to " + std::to_string(it->width - 1) + ")"});
          break;
        }
      if (qs.reference == studies::Reference::MartinMoyce &&
          std::none_of(member.spec.probes.begin(), member.spec.probes.end(),
                       [](const ProbeSpec& p) { return p.kind == ProbeKind::SurgeFront; }))
        problems.push_back({at_q + "/reference", "reference", who + "'martin_moyce' needs a surge_front probe in the case"});
      if (const std::string why = studies::reference_unavailable(qs.reference, member.spec); !why.empty())
        problems.push_back({at_q + "/reference", "reference", who + why});
    }
    member.case_doc = std::move(doc_m);
    member.estimated_particle_steps = studies::rough_particle_steps(member.spec);
    study.members.push_back(std::move(member));
  }
  if (const auto r = study.refine_axis(); r && problems.empty()) {
    std::set<double> spacings;
    for (const auto& m : study.members) spacings.insert(m.axis_values[study.axes[*r].name].get<double>());
    const std::size_t others = study.members.size() / static_cast<std::size_t>(study.axes[*r].refine->levels);
    if (spacings.size() * std::max<std::size_t>(others, 1) < study.members.size())
      problems.push_back({"/axes/" + std::to_string(*r) + "/refine", "duplicate",
                          "two levels of the ladder snap to the same spacing (ratio " +
                              fmt(study.axes[*r].refine->ratio) + "): use a larger ratio"});
  }
  if (!problems.empty()) throw ValidationError(std::move(problems));
  return study;
}

}  // namespace liqsph::api
