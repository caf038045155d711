#pragma once
// Reading a case file: JSON text -> validated liqsph::CaseSpec.
//
//   liqsph::CaseSpec spec = liqsph::api::parse_case(text);   // throws ValidationError
//
// The steps are (1) JSON syntax, (2) the JSON Schema schemas/case.schema.json (embedded in
// the library), (3) mapping to CaseSpec with every default filled in, (4) semantic checks
// that a schema cannot express. Each step reports all of its problems at once; a later step
// runs only when the earlier ones found nothing.
#include <string>

#include <nlohmann/json.hpp>

#include "api/validation_error.hpp"
#include "core/case_spec.hpp"

namespace liqsph::api {

// Parses and validates a case. Malformed JSON gives one violation with pointer "" and rule
// "syntax" whose message names the line and column. CaseSpec::source_json is `json_text`
// unchanged. Materials keep the order of the file.
CaseSpec parse_case(const std::string& json_text);

// Same for an already parsed document. source_json is doc.dump(); materials come in the
// order of the object's iteration (alphabetical for nlohmann::json).
CaseSpec parse_case(const nlohmann::json& doc);

// Schema check only (step 2): every violation, empty when the document conforms.
std::vector<Violation> schema_violations(const nlohmann::json& doc);

// The case schema (JSON Schema draft-07) as compiled into the library, its rheology members
// written from core/rheology's registry (api/registry_schema.hpp).
const std::string& case_schema_text();

// Folder that held the schema when the library was built (for tools run from a source
// tree; an installed binary should use case_schema_text()).
const char* case_schema_source_dir();

}  // namespace liqsph::api
