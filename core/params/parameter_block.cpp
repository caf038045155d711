#include "core/params/parameter_block.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "core/error.hpp"

namespace liqsph::params {

Values::Values(std::initializer_list<std::pair<std::string, double>> items) {
  for (const auto& [name, value] : items) set(name, value);
}

void Values::set(std::string_view name, double value) {
  for (auto& [n, v] : items_)
    if (n == name) {
      v = value;
      return;
    }
  items_.emplace_back(std::string(name), value);
}

bool Values::contains(std::string_view name) const {
  for (const auto& item : items_)
    if (item.first == name) return true;
  return false;
}

double Values::operator[](std::string_view name) const {
  for (const auto& [n, v] : items_)
    if (n == name) return v;
  throw std::logic_error("parameter '" + std::string(name) + "' was not resolved (is it in its block?)");
}

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  std::string s = buf;  // 1e+06 -> 1e6, 1e-05 -> 1e-5, as the schema's text writes them
  if (auto e = s.find('e'); e != std::string::npos) {
    std::string mantissa = s.substr(0, e), exponent = s.substr(e + 1);
    const bool negative = exponent[0] == '-';
    exponent.erase(0, exponent[0] == '+' || exponent[0] == '-' ? 1 : 0);
    exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
    s = mantissa + "e" + (negative ? "-" : "") + exponent;
  }
  return s;
}

namespace {
// A value as given, to the digit: a whole number in full, any other with 17 significant digits.
std::string exact_number(double v) {
  char buf[40];
  if (std::isfinite(v) && v == std::floor(v) && std::abs(v) < 1e15)
    std::snprintf(buf, sizeof buf, "%.0f", v);
  else
    std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
}  // namespace

std::string describe_bounds(const Parameter& p) {
  const std::string name(p.name);
  const bool lo = std::isfinite(p.minimum), hi = std::isfinite(p.maximum);
  std::string s;
  if (lo) s = format_number(p.minimum) + (p.exclusive_minimum ? " < " : " <= ");
  if (lo || hi) s += name;
  if (hi) s += " <= " + format_number(p.maximum);
  return s;
}

Values resolve(Block block, const Values& given, const std::string& pointer) {
  for (const auto& [name, value] : given.items()) {
    bool known = false;
    for (const Parameter& p : block) known = known || p.name == name;
    if (!known) {
      std::string list;
      for (const Parameter& p : block) list += (list.empty() ? "" : ", ") + std::string(p.name);
      throw CaseError(pointer + "/" + name,
                      "unknown parameter '" + name + "' (this one takes: " + (list.empty() ? "none" : list) + ")");
    }
  }
  Values out;
  for (const Parameter& p : block) {
    const std::string at = pointer + "/" + std::string(p.name);
    if (!given.contains(p.name)) {
      if (p.required()) throw CaseError(at, "'" + std::string(p.name) + "' (" + std::string(p.unit) + ") is required");
      out.set(p.name, p.default_value);
      continue;
    }
    const double v = given[p.name];
    if (!p.admits(v))
      throw CaseError(at, std::string(p.name) + " = " + exact_number(v) + " is out of bounds: " + describe_bounds(p) +
                              " (" + std::string(p.unit) + ")");
    out.set(p.name, v);
  }
  return out;
}

}  // namespace liqsph::params
