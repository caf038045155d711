#include "api/validation_error.hpp"

namespace liqsph::api {

bool operator==(const Violation& a, const Violation& b) {
  return a.pointer == b.pointer && a.rule == b.rule && a.message == b.message;
}

std::string format_violations(const std::vector<Violation>& violations) {
  std::string out;
  for (const auto& v : violations) {
    out += "  ";
    out += v.pointer.empty() ? std::string("(document)") : v.pointer;
    out += " [" + v.rule + "]: " + v.message + "\n";
  }
  return out;
}

namespace {
std::string summary(const std::vector<Violation>& violations) {
  const auto n = violations.size();
  std::string head = "invalid case: " + std::to_string(n) + (n == 1 ? " problem" : " problems");
  if (n == 0) return head;
  return head + "\n" + format_violations(violations);
}
}  // namespace

ValidationError::ValidationError(std::vector<Violation> violations)
    : std::runtime_error(summary(violations)), violations_(std::move(violations)) {}

}  // namespace liqsph::api
