#include "host/sim/scenario.hpp"

#include <gtest/gtest.h>

namespace {

using lazo::sim::Profile;
using lazo::sim::Scenario;

TEST(Scenario, ProfilesArePiecewiseConstant) {
  const Profile p = Profile::parse("0:1.5,2:3,4.5:0.5", "--pot", 0, 5);
  EXPECT_EQ(p.at(0), 1.5);
  EXPECT_EQ(p.at(1.99), 1.5);
  EXPECT_EQ(p.at(2), 3);
  EXPECT_EQ(p.at(100), 0.5);
  EXPECT_EQ(Profile::parse("2.5", "--pot", 0, 5).at(10), 2.5);
}

TEST(Scenario, MalformedProfilesAreRefusedWithTheirOption) {
  for (const char* bad : {"", "a:1", "1:b", "2:1,1:2", "0:6", "-1:2", "1,2", "0:1,"}) {
    try {
      Profile::parse(bad, "--pot", 0, 5);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--pot"), std::string::npos) << e.what();
    }
  }
}

TEST(Scenario, NonPositiveComponentsAndDurationsAreRefused) {
  Scenario s;
  s.plant.c2 = 0;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = Scenario();
  s.plant.r1 = -5;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = Scenario();
  s.duration = 0;
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = Scenario();
  EXPECT_NO_THROW(s.validate());
  EXPECT_EQ(s.samples(), 480u);
}

}  // namespace

namespace {

TEST(Scenario, SensorFaultsParseAndActOnTheConvertedValue) {
  using lazo::sim::SensorFault;
  const SensorFault f = SensorFault::parse("2.5:stuck:1.5");
  EXPECT_EQ(f.kind, SensorFault::Kind::kStuck);
  EXPECT_DOUBLE_EQ(f.t, 2.5);
  EXPECT_DOUBLE_EQ(f.duration, 1.5);
  EXPECT_DOUBLE_EQ(SensorFault::parse("3:open").duration, 0.0);  // to the end
  for (const char* bad : {"", "3", "3:", "x:open", "3:foo", "-1:open", "3:open:0", "3:open:nan",
                          "3:open:1:2", "inf:short"}) {
    try {
      SensorFault::parse(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--a2-fault"), std::string::npos) << bad;
    }
  }
  lazo::sim::Scenario s;
  s.sensorFaults = {SensorFault::parse("1:open:1"), SensorFault::parse("3:short:1"),
                    SensorFault::parse("5:stuck")};
  const auto sensor = lazo::sim::sensorModel(s);
  ASSERT_TRUE(sensor);
  EXPECT_DOUBLE_EQ(sensor(2.0, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(sensor(2.0, 1.5), 5.0);
  EXPECT_DOUBLE_EQ(sensor(2.1, 2.5), 2.1);
  EXPECT_DOUBLE_EQ(sensor(2.0, 3.5), 0.0);
  EXPECT_DOUBLE_EQ(sensor(2.2, 4.9), 2.2);
  EXPECT_DOUBLE_EQ(sensor(3.0, 5.0), 2.2);  // held: the last value before the fault
  EXPECT_DOUBLE_EQ(sensor(1.0, 9.0), 2.2);
}

}  // namespace
