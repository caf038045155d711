#pragma once
// Reading a study (issue 10, schemas/study.schema.json): JSON -> the list of member cases,
// each validated as an ordinary case before any is run.
//
//   api::Study s = api::parse_study(doc, resolve);   // throws ValidationError
//
// Every violation is located by a JSON pointer into the study document. A member whose
// case is invalid is reported with its axis values and the pointer of each violation in
// the member's case (prefixed "/base"), so "/base/numerics/time_step/dt" names the value
// the axis set.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/case_spec.hpp"
#include "core/studies/quantity.hpp"

namespace liqsph::api {

// A shipped case by name -> its JSON; returns nullopt for an unknown name.
using CaseResolver = std::function<std::optional<nlohmann::json>(const std::string& name)>;

struct RefineAxis {
  int levels = 2;
  double ratio = 1.4142;
  bool base_is_finest = false;
  int time_step_exponent = 0;  // 1 or 2; 0 = auto (study_refine.hpp)
};

struct StudyAxis {
  std::string name;      // column name
  std::string pointer;   // empty for a refine axis
  std::vector<nlohmann::json> values;
  std::optional<RefineAxis> refine;
  std::size_t size() const { return refine ? static_cast<std::size_t>(refine->levels) : values.size(); }
};

struct StudyMember {
  std::size_t index = 0;            // 0-based, in the order of expansion (grid: last axis fastest)
  nlohmann::json axis_values;       // {axis name: value}; a refine axis gives the spacing used
  nlohmann::json case_doc;          // the member's case
  CaseSpec spec;                    // validated
  std::vector<std::string> notes;   // what the refinement had to adjust, if anything
  double estimated_particle_steps = 0.0;  // fluid particles x steps, for cheapest-first order
};

struct Study {
  std::string name, description;
  nlohmann::json base;  // the base case, resolved
  std::vector<StudyAxis> axes;
  bool zip = false;
  std::vector<studies::QuantitySpec> quantities;
  std::vector<StudyMember> members;
  // Members in the order to run them: cheapest first, so the table fills early.
  std::vector<std::size_t> run_order() const;
  // The index of the refine axis, if the study has one.
  std::optional<std::size_t> refine_axis() const;
};

// Limits a server (or the CLI) puts on a study.
struct StudyLimits {
  std::size_t max_members = 64;
};

Study parse_study(const nlohmann::json& doc, const CaseResolver& resolve, const StudyLimits& limits = {});
Study parse_study(const std::string& json_text, const CaseResolver& resolve, const StudyLimits& limits = {});

// schemas/study.schema.json as compiled into the library.
const std::string& study_schema_text();

// "  spacing = 1.77e-05, /numerics/time_step/dt = 5e-05" for tables and messages.
std::string describe_axis_values(const nlohmann::json& axis_values);

}  // namespace liqsph::api
