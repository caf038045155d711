#pragma once
// Errors of the case parser: every problem found in a case file, each located by an
// RFC 6901 JSON pointer into the document.
#include <stdexcept>
#include <string>
#include <vector>

namespace liqsph::api {

// One problem in a case.
//  pointer: RFC 6901 JSON pointer of the offending value ("" = the whole document). It
//           always names a location that exists: a missing required member is reported at
//           its parent object, an unknown member at the member itself.
//  rule:    the JSON Schema keyword that failed ("type", "required", "additionalProperties",
//           "minimum", "exclusiveMinimum", "enum", "oneOf", "not", "minItems", ...), "syntax"
//           for malformed JSON, or a semantic rule ("dimension", "bounds", "reference",
//           "fluid_required", "inside_domain", "unknown_field", "duplicate", "range",
//           "particle_cap").
//  message: a readable sentence.
struct Violation {
  std::string pointer;
  std::string rule;
  std::string message;
};

bool operator==(const Violation& a, const Violation& b);

// Thrown by parse_case; what() summarises every violation, one per line.
class ValidationError : public std::runtime_error {
 public:
  explicit ValidationError(std::vector<Violation> violations);
  const std::vector<Violation>& violations() const { return violations_; }

 private:
  std::vector<Violation> violations_;
};

// "  /bodies/0/box/min [dimension]: ..." lines, as used by ValidationError::what().
std::string format_violations(const std::vector<Violation>& violations);

}  // namespace liqsph::api
