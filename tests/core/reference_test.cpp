// Reference and switch logic against the seed's Listing 1: map(n, 0, 1023, 1000, 3500) / 1000,
// square wave 3.5 V first, 6 s half period, switch polled every 500 ms.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "firmware/core/application.hpp"
#include "firmware/core/reference.hpp"
#include "hal/host/host_board.hpp"
#include "tests/support/host_app.hpp"

namespace {

using namespace lazo;

double q1ToVolts(int16_t q1) {
  return q1 / 2.0 * 5.0 / 1023.0;
}

TEST(Reference, PotentiometerMapsZeroToOneVoltAndFullScaleToThreeAndAHalf) {
  EXPECT_NEAR(q1ToVolts(core::potentiometerReferenceQ1(0)), 1.0, 0.1001 * 5 / 1023);
  EXPECT_NEAR(q1ToVolts(core::potentiometerReferenceQ1(1023)), 3.5, 0.1001 * 5 / 1023);
  // Linear in between, within the SignalQ1 rounding (409.2 + n half counts stored as 409 + n: 0.1
  // count).
  for (uint16_t n = 0; n <= 1023; ++n) {
    EXPECT_NEAR(q1ToVolts(core::potentiometerReferenceQ1(n)), 1.0 + 2.5 * n / 1023.0,
                0.1001 * 5 / 1023 + 1e-12);
  }
  EXPECT_EQ(core::potentiometerReferenceQ1(5000), core::potentiometerReferenceQ1(1023));
}

TEST(Reference, SquareWaveLevels) {
  EXPECT_NEAR(q1ToVolts(core::squareWaveQ1(0)), 3.5, 0.1001 * 5 / 1023);
  EXPECT_NEAR(q1ToVolts(core::squareWaveQ1(59)), 3.5, 0.1001 * 5 / 1023);
  EXPECT_NEAR(q1ToVolts(core::squareWaveQ1(60)), 1.0, 0.1001 * 5 / 1023);
  EXPECT_NEAR(q1ToVolts(core::squareWaveQ1(120)), 3.5, 0.1001 * 5 / 1023);
}

TEST(Reference, SquarePhaseAdvancedSampleBySampleIsTheRemainderOfTheDivision) {
  // Against tick mod 2 x half, from a division at any tick, one sample at a time and in gaps of
  // up to 3 (missed samples), for the seed's 60, the extremes and an odd half period.
  for (uint16_t half : {uint16_t(60), core::kSquareHalfPeriodMinSamples, uint16_t(37),
                        core::kSquareHalfPeriodMaxSamples}) {
    for (uint32_t start : {0u, 119u, 4000000000u}) {
      uint32_t tick = start;
      uint16_t phase = uint16_t(tick % (2u * half));
      for (int i = 0; i < 30000; ++i) {
        const uint16_t gap = uint16_t(1 + (i % 7 == 0) * (i % 3));
        tick += gap;
        phase = core::advanceSquarePhase(phase, gap, half);
        ASSERT_EQ(phase, tick % (2u * half)) << half << " " << tick;
        ASSERT_EQ(core::squareLevelQ1(phase, half), core::squareWaveQ1(tick, half));
      }
    }
  }
}

TEST(Reference, TheHalfPeriodSettingHoldsOverAWarmReset) {
  // A 3.7-s half period as the image's setting: high for samples 0..36 of each 74, through an
  // external reset at sample 500 (the phase goes on from the retained sample count).
  core::Settings image = core::defaultSettings();
  image.squareHalfPeriodSamples = 37;
  test::HostApp host({}, image);
  for (int k = 0; k < 1000; ++k) {
    if (k == 500) host.reset(hal::ResetCause::kExternal);
    host.step();
    const uint32_t tick = host.app->tick();
    ASSERT_EQ(host.app->snapshot().referenceQ1,
              tick % 74 < 37 ? core::kReferenceHighQ1 : core::kReferenceLowQ1)
        << k << " " << tick;
  }
}

// The application on the host board: which reference did each PI step use?
struct AppRun {
  std::vector<int16_t> references;
  std::vector<core::ReferenceSource> modes;
};

AppRun runApplication(uint32_t samples, std::function<bool(double)> switchHigh,
                      std::function<double(double)> pot = nullptr) {
  hal::host::BoardConfig config;
  config.switchHigh = std::move(switchHigh);
  config.potentiometer = std::move(pot);
  test::HostApp host(config);
  AppRun run;
  for (uint32_t i = 0; i < samples; ++i) {
    host.step();
    run.references.push_back(host.app->snapshot().referenceQ1);
    run.modes.push_back(host.app->activeReference());
  }
  return run;
}

TEST(Reference, SquareWaveHalfPeriodIsExactlySixtySamplesHighFirst) {
  const AppRun run = runApplication(1200, nullptr);
  for (uint32_t k = 0; k < 1200; ++k) {
    const bool high = (k / 60) % 2 == 0;
    ASSERT_EQ(run.references[k], high ? core::kReferenceHighQ1 : core::kReferenceLowQ1) << k;
  }
}

TEST(Reference, SwitchChangeIsPickedUpWithinHalfASecond) {
  // Switch goes HIGH at 1.23 s and back LOW at 3.01 s; the poll runs every 5 samples.
  const AppRun run = runApplication(
      50, [](double t) { return t >= 1.23 && t < 3.01; }, [](double) { return 2.5; });
  size_t firstPot = 0, firstSquareAgain = 0;
  for (size_t k = 0; k < run.modes.size(); ++k) {
    if (!firstPot && run.modes[k] == core::ReferenceSource::kPotentiometer) firstPot = k;
    if (firstPot && !firstSquareAgain && run.modes[k] == core::ReferenceSource::kSquareWave) {
      firstSquareAgain = k;
    }
  }
  EXPECT_EQ(firstPot, 15u);  // first poll at or after 1.23 s is at 1.5 s
  EXPECT_LE(firstPot * 0.1 - 1.23, 0.5);
  EXPECT_EQ(firstSquareAgain, 35u);
  EXPECT_LE(firstSquareAgain * 0.1 - 3.01, 0.5);
  // 2.5 V on A1 reads 512 counts: r = 1 + 2.5 * 512 / 1023 V.
  EXPECT_NEAR(q1ToVolts(run.references[20]), 1.0 + 2.5 * 512 / 1023.0, 0.001);
}

}  // namespace
