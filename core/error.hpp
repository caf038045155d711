#pragma once
// Error types of the core layer. The api/ layer has its own (with JSON pointers).
#include <stdexcept>
#include <string>

namespace liqsph {

// A case that the engine cannot build (inconsistent geometry, too many particles, ...).
// `where` is a JSON pointer into the case when the problem maps to one field.
class CaseError : public std::runtime_error {
 public:
  CaseError(std::string where, const std::string& what)
      : std::runtime_error(what), where_(std::move(where)) {}
  const std::string& where() const { return where_; }

 private:
  std::string where_;
};

}  // namespace liqsph
