// The firmware header: the same Q15 constants the firmware's defaults compute, refusals.
#include "host/design/controller_header.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "firmware/core/controller_record.hpp"
#include "host/design/monte_carlo.hpp"

namespace lazo {
namespace design {
namespace {

Design seedGainDesign(double gain, double ts = 0.1) {
  DesignOptions o;
  o.gain = gain;
  o.zero = 0.406;  // ZOH zero 1 - 0.0406 = 0.9594: the firmware's default C(z)
  o.evaluation.ts = ts;
  return designPi(ladderTransferFunction(plant::RcLadder()), Specs(), o);
}

TEST(DesignHeader, SeedConstantsMatchTheFirmwareDefaults) {
  // controller_config.hpp's default block computes the Q15 gains of K = 1.5996, z0 = 0.9594.
  const HeaderConstants h = headerConstants(seedGainDesign(1.5996));
  EXPECT_NEAR(h.zero, 0.9594, 1e-9);
  EXPECT_EQ(h.e0Q15, core::defaultControllerRecord().piG0Q15);
  EXPECT_EQ(h.e1Q15, core::defaultControllerRecord().piG1Q15);
  const std::string text = controllerHeader(seedGainDesign(1.5996), "seed ladder");
  EXPECT_NE(text.find("constexpr double kGain = 1.5996;"), std::string::npos);
  EXPECT_NE(text.find("constexpr AntiWindup kAntiWindup = AntiWindup::kNone;"), std::string::npos);
  EXPECT_NE(text.find("namespace controller_constants"), std::string::npos);
  EXPECT_NE(text.find("seed ladder"), std::string::npos);
}

TEST(DesignHeader, RefusesWhatTheFirmwareCannotRun) {
  // Q15 holds |g| < 1 PWM count per ADC count: K < 1023/255 = 4.01 V/V.
  EXPECT_THROW(headerConstants(seedGainDesign(4.5)), std::invalid_argument);
  EXPECT_NO_THROW(headerConstants(seedGainDesign(4.0)));
  // The firmware samples every 100 ms.
  try {
    headerConstants(seedGainDesign(1.6, 0.2));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("100 ms"), std::string::npos);
  }
  const std::string path = testing::TempDir() + "lazo_refused_header.hpp";
  std::remove(path.c_str());
  EXPECT_THROW(writeControllerHeader(seedGainDesign(4.5), "", path), std::invalid_argument);
  EXPECT_FALSE(std::ifstream(path).good()) << "a refused header must not be written";
  writeControllerHeader(seedGainDesign(1.6), "", path);
  EXPECT_TRUE(std::ifstream(path).good());
  std::remove(path.c_str());
}

}  // namespace
}  // namespace design
}  // namespace lazo
