#pragma once
// A parameter block (issue 13 §3): what a pluggable piece of physics declares about each
// scalar it takes (name, unit, default, bounds, one line of meaning) once, beside the code
// that uses it. core/ checks values against the block (resolve); api/ reads a block from JSON
// and writes it into the case schema without knowing the piece (api/parameter_json.hpp). The
// pattern is CB-Geo mpm's materials, which read their properties by name from one table, with
// the table's declaration kept in the material's own file as a LAMMPS pair style keeps its
// coefficients.
#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace liqsph::params {

inline constexpr double kRequired = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kUnbounded = std::numeric_limits<double>::infinity();

struct Parameter {
  std::string_view name;
  std::string_view unit;         // as the schema's descriptions spell it: "Pa s", "1/s", "none"
  std::string_view description;  // what it is, citing the equation or paper it comes from
  double default_value = kRequired;  // kRequired: a case must give it
  double minimum = -kUnbounded;
  double maximum = kUnbounded;
  bool exclusive_minimum = false;  // value > minimum rather than >= minimum
  bool integer = false;            // a whole number (the schema's "integer")

  bool required() const { return std::isnan(default_value); }
  bool admits(double v) const {
    return std::isfinite(v) && (exclusive_minimum ? v > minimum : v >= minimum) && v <= maximum &&
           (!integer || v == std::floor(v));
  }
};

using Block = std::span<const Parameter>;

// Named values, as a case gives them or as resolve() completes them.
class Values {
 public:
  Values() = default;
  Values(std::initializer_list<std::pair<std::string, double>> items);
  void set(std::string_view name, double value);
  bool contains(std::string_view name) const;
  // The value of `name`; std::logic_error when there is none (a model reading a parameter its
  // block does not declare is a programming error, not a case error).
  double operator[](std::string_view name) const;
  const std::vector<std::pair<std::string, double>>& items() const { return items_; }

 private:
  std::vector<std::pair<std::string, double>> items_;
};

// `given` completed by `block`'s defaults and checked against it. Throws CaseError at
// pointer + "/" + name for a required value that is missing, a value outside its bounds, or a
// name the block does not declare.
Values resolve(Block block, const Values& given, const std::string& pointer);

// A number as the schema's text writes it: "0.5", "1e6", "1e-5".
std::string format_number(double v);

// The bounds as text, e.g. "0 < reference_shear_rate <= 1e6" ("" when unbounded).
std::string describe_bounds(const Parameter& p);

}  // namespace liqsph::params
