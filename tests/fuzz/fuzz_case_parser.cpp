// libFuzzer target: bytes -> liqsph::api::parse_case -> (when it parses) the daemon's
// admission limits (liqsphd::admission_violations, default Limits).
//
// The contract checked, beyond "no crash, no sanitizer report":
//  - parse_case either returns or throws ValidationError: any other exception escaping it
//    is a finding (the daemon's submit turns some types into 400/422, but a case file read
//    by any other caller would see it raw);
//  - a ValidationError holds at least one violation, each with a rule and a message, and a
//    pointer that is "" or an RFC 6901 pointer naming a location that exists in the
//    document (validation_error.hpp promises it; a client fixes its case by that pointer);
//  - admission_violations never throws and obeys the same rules about its violations.
// A broken rule aborts with a message saying which, so libFuzzer keeps the input.
#include <cxxabi.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <typeinfo>

#include <nlohmann/json.hpp>

#include "api/case_parser.hpp"
#include "server/admission.hpp"

namespace {

using liqsph::api::Violation;

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "fuzz_case_parser: %s\n", what.c_str());
  std::abort();
}

std::string type_name(const std::type_info& t) {
  int status = 0;
  std::unique_ptr<char, void (*)(void*)> name(abi::__cxa_demangle(t.name(), nullptr, nullptr, &status), std::free);
  return status == 0 && name ? name.get() : t.name();
}

// `doc` is null when the text is not JSON (then only "" can be named).
void check_violations(const std::vector<Violation>& vs, const nlohmann::json* doc, const char* where) {
  for (const auto& v : vs) {
    const std::string id = std::string(where) + " violation '" + v.pointer + "' [" + v.rule + "]";
    if (v.rule.empty() || v.message.empty()) fail(id + " has no rule or no message");
    if (v.pointer.empty()) continue;
    if (v.pointer[0] != '/') fail(id + " is not a JSON pointer");
    if (!doc) fail(id + " names a location in a text that is not JSON");
    try {
      if (!doc->contains(nlohmann::json::json_pointer(v.pointer)))
        fail(id + " names a location that does not exist in the document");
    } catch (const nlohmann::json::exception& e) {
      fail(id + " is not a valid JSON pointer: " + e.what());
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // What the parser saw, to check pointers against (nlohmann::json, as parse_case uses).
  const auto doc = nlohmann::json::parse(text, nullptr, false);
  const nlohmann::json* parsed = doc.is_discarded() ? nullptr : &doc;
  liqsph::CaseSpec spec;
  try {
    spec = liqsph::api::parse_case(text);
  } catch (const liqsph::api::ValidationError& e) {
    if (e.violations().empty()) fail("ValidationError without a violation");
    check_violations(e.violations(), parsed, "parse_case");
    return 0;
  } catch (const std::exception& e) {
    fail("parse_case let a " + type_name(typeid(e)) + " escape: " + e.what());
  } catch (...) {
    fail("parse_case threw something that is not a std::exception");
  }
  if (!parsed) fail("parse_case accepted a text that is not JSON");
  try {
    check_violations(liqsphd::admission_violations(spec, liqsphd::Limits{}), parsed, "admission");
  } catch (const std::exception& e) {
    fail("admission_violations let a " + type_name(typeid(e)) + " escape: " + e.what());
  }
  return 0;
}
