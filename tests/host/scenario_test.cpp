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
