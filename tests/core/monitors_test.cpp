// check_limits: which stability monitor stops a run, with what value and limit, and in
// which order of severity; nothing while every value is within its limit.
#include <gtest/gtest.h>

#include <string>

#include "core/sim/monitors.hpp"

using liqsph::check_limits;
using liqsph::MonitorValues;
using liqsph::StabilityLimits;

namespace {

StabilityLimits limits() {
  StabilityLimits l;
  l.max_density_deviation = 0.05;
  l.max_speed = 12.5;
  l.stop_on_wall_crossing = true;
  return l;
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST(Monitors, NothingWithinLimits) {
  MonitorValues m;
  EXPECT_FALSE(check_limits(m, limits(), 0.0, 0).has_value());
  // At the limits exactly is still within them; the quantities without a stop limit
  // (acceleration, sound speed, viscosity: they drive the time step) never stop a run.
  m.max_density_deviation = 0.05;
  m.max_speed = 12.5;
  m.max_acceleration = 1e9;
  m.max_sound_speed = 1e6;
  m.max_kinematic_viscosity = 1e3;
  EXPECT_FALSE(check_limits(m, limits(), 1.25, 300).has_value());
}

TEST(Monitors, NonFinite) {
  MonitorValues m;
  m.non_finite = 3;
  const auto r = check_limits(m, limits(), 0.125, 42);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->monitor, "non_finite");
  EXPECT_EQ(r->value, 3.0);
  EXPECT_EQ(r->limit, 0.0);
  EXPECT_EQ(r->time, 0.125);
  EXPECT_EQ(r->step, 42);
  EXPECT_TRUE(contains(r->message, "3 particle(s)")) << r->message;
  EXPECT_TRUE(contains(r->message, "step 42")) << r->message;
}

TEST(Monitors, LeftDomain) {
  MonitorValues m;
  m.left_domain = 7;
  const auto r = check_limits(m, limits(), 2.5, 9001);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->monitor, "left_domain");
  EXPECT_EQ(r->value, 7.0);
  EXPECT_EQ(r->limit, 0.0);
  EXPECT_EQ(r->time, 2.5);
  EXPECT_EQ(r->step, 9001);
  EXPECT_TRUE(contains(r->message, "7 fluid particle(s) left the domain")) << r->message;
}

TEST(Monitors, WallCrossingOnlyWhenEnabled) {
  MonitorValues m;
  m.wall_crossings = 2;
  const auto r = check_limits(m, limits(), 0.5, 10);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->monitor, "wall_crossing");
  EXPECT_EQ(r->value, 2.0);
  EXPECT_EQ(r->limit, 0.0);
  EXPECT_TRUE(contains(r->message, "2 fluid particle(s) crossed a wall")) << r->message;
  StabilityLimits off = limits();
  off.stop_on_wall_crossing = false;
  EXPECT_FALSE(check_limits(m, off, 0.5, 10).has_value());
}

TEST(Monitors, DensityDeviation) {
  MonitorValues m;
  m.max_density_deviation = 0.0625;
  const auto r = check_limits(m, limits(), 0.75, 11);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->monitor, "density_deviation");
  EXPECT_EQ(r->value, 0.0625);
  EXPECT_EQ(r->limit, 0.05);
  EXPECT_EQ(r->time, 0.75);
  EXPECT_EQ(r->step, 11);
  EXPECT_TRUE(contains(r->message, "0.062500")) << r->message;
  EXPECT_TRUE(contains(r->message, "0.050000")) << r->message;
}

TEST(Monitors, Speed) {
  MonitorValues m;
  m.max_speed = 13.0;
  const auto r = check_limits(m, limits(), 1.0, 12);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->monitor, "speed");
  EXPECT_EQ(r->value, 13.0);
  EXPECT_EQ(r->limit, 12.5);
  EXPECT_TRUE(contains(r->message, "m/s")) << r->message;
  // Just above the limit stops; the default limits are used when not overridden.
  m.max_speed = 12.5 * (1.0 + 1e-12);
  EXPECT_TRUE(check_limits(m, limits(), 1.0, 12).has_value());
  m.max_speed = 999.0;
  EXPECT_FALSE(check_limits(m, StabilityLimits{}, 1.0, 12).has_value());
  m.max_speed = 1001.0;
  const auto d = check_limits(m, StabilityLimits{}, 1.0, 12);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->limit, 1e3);
}

// With several limits crossed at once, the most severe is reported:
// non_finite > left_domain > wall_crossing > density_deviation > speed.
TEST(Monitors, OrderOfSeverity) {
  MonitorValues m;
  m.non_finite = 1;
  m.left_domain = 1;
  m.wall_crossings = 1;
  m.max_density_deviation = 1.0;
  m.max_speed = 1e6;
  const char* expected[] = {"non_finite", "left_domain", "wall_crossing", "density_deviation",
                            "speed"};
  for (const char* name : expected) {
    const auto r = check_limits(m, limits(), 0.0, 0);
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(r->monitor, name);
    // Clear the reported one; the next in severity must come up.
    if (r->monitor == "non_finite") m.non_finite = 0;
    else if (r->monitor == "left_domain") m.left_domain = 0;
    else if (r->monitor == "wall_crossing") m.wall_crossings = 0;
    else if (r->monitor == "density_deviation") m.max_density_deviation = 0.0;
    else m.max_speed = 0.0;
  }
  EXPECT_FALSE(check_limits(m, limits(), 0.0, 0).has_value());
}

}  // namespace
