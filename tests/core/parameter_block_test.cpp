// A parameter block fills its defaults, refuses what it does not declare, and names the
// parameter at fault (core/params/parameter_block.hpp).
#include <gtest/gtest.h>

#include <stdexcept>

#include "core/error.hpp"
#include "core/params/parameter_block.hpp"

namespace liqsph::params {
namespace {

const Parameter kBlock[] = {
    {.name = "consistency", .unit = "Pa s^n", .description = "K", .minimum = 0, .maximum = 1e6, .exclusive_minimum = true},
    {.name = "flow_index", .unit = "none", .description = "n", .default_value = 1.0, .minimum = 0.1, .maximum = 2.0},
};

std::string where(const Values& given) {
  try {
    resolve(kBlock, given, "/materials/mud/rheology");
  } catch (const CaseError& e) {
    return e.where();
  }
  return "";
}

TEST(ParameterBlock, FillsDefaultsAndKeepsGivenValues) {
  const Values v = resolve(kBlock, {{"consistency", 2.5}}, "/r");
  EXPECT_DOUBLE_EQ(v["consistency"], 2.5);
  EXPECT_DOUBLE_EQ(v["flow_index"], 1.0);
  EXPECT_DOUBLE_EQ(resolve(kBlock, {{"consistency", 1}, {"flow_index", 0.5}}, "/r")["flow_index"], 0.5);
  EXPECT_THROW((void)v["yield_stress"], std::logic_error);
}

TEST(ParameterBlock, NamesTheParameterAtFault) {
  EXPECT_EQ(where({}), "/materials/mud/rheology/consistency");                          // required
  EXPECT_EQ(where({{"consistency", 0.0}}), "/materials/mud/rheology/consistency");      // exclusive minimum
  EXPECT_EQ(where({{"consistency", 1}, {"flow_index", 2.5}}), "/materials/mud/rheology/flow_index");
  EXPECT_EQ(where({{"consistency", 1}, {"flow_index", std::nan("")}}), "/materials/mud/rheology/flow_index");
  EXPECT_EQ(where({{"consistency", 1}, {"index", 1}}), "/materials/mud/rheology/index");  // not declared
  EXPECT_EQ(where({{"consistency", 1e6}, {"flow_index", 0.1}}), "");                      // both bounds inclusive
}

TEST(ParameterBlock, DescribesItsBounds) {
  EXPECT_EQ(describe_bounds(kBlock[0]), "0 < consistency <= 1e6");
  EXPECT_EQ(describe_bounds(kBlock[1]), "0.1 <= flow_index <= 2");
  EXPECT_EQ(describe_bounds(Parameter{.name = "free"}), "");
  EXPECT_EQ(format_number(1e-5), "1e-5");
  EXPECT_EQ(format_number(-2.5e12), "-2.5e12");
  EXPECT_EQ(format_number(1e100), "1e100");
}

}  // namespace
}  // namespace liqsph::params
