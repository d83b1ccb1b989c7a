// Telemetry formatting against Arduino's Serial.print(float, 2) (round half up, two decimals).
#include "firmware/core/telemetry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "firmware/core/application.hpp"
#include "hal/host/host_board.hpp"

namespace {

using namespace lazo;

std::string line(uint16_t r, uint16_t y, uint16_t u) {
  char buf[core::kTelemetryLineMax];
  const uint8_t n = core::formatTelemetryLine(buf, r, y, u);
  return std::string(buf, n);
}

TEST(Telemetry, SeedLineFormat) {
  EXPECT_EQ(line(100, 98, 123), "r:1.00\ty:0.98\tu:1.23\r\n");
  EXPECT_EQ(line(0, 0, 0), "r:0.00\ty:0.00\tu:0.00\r\n");
  EXPECT_EQ(line(500, 500, 500), "r:5.00\ty:5.00\tu:5.00\r\n");
  EXPECT_EQ(line(500, 500, 500).size(), 22u);
}

TEST(Telemetry, AdcCountsRoundLikeArduinoPrint) {
  for (uint16_t n = 0; n <= 1023; ++n) {
    const double volts = n * 5.0 / 1023.0;
    EXPECT_EQ(core::centivoltsFromAdc(n), uint16_t(std::floor(volts * 100 + 0.5 + 1e-9))) << n;
  }
}

TEST(Telemetry, PwmCountsRoundLikeArduinoPrint) {
  for (int c = 0; c <= 255; ++c) {
    EXPECT_EQ(core::centivoltsFromPwm(uint8_t(c)),
              uint16_t(std::floor(c / 51.0 * 100 + 0.5 + 1e-9)));
  }
  EXPECT_EQ(core::centivoltsFromPwm(255), 500);
}

TEST(Telemetry, ReferenceLevelsPrintAsTheSeedDoes) {
  EXPECT_EQ(core::centivoltsFromSignalQ1(core::kReferenceHighQ1), 350);
  EXPECT_EQ(core::centivoltsFromSignalQ1(core::kReferenceLowQ1), 100);
  EXPECT_EQ(core::centivoltsFromSignalQ1(-5), 0);
}

TEST(Telemetry, FullQueueDropsWholeLinesAndCountsThem) {
  // A UART that never drains: the 32-byte queue takes one 23-byte line, then every line is dropped
  // whole, and the loop keeps running (one PI step per sample).
  hal::host::Board board({});
  hal::host::attach(&board);
  core::Application<core::AntiWindup::kNone> app;
  // Two samples in the same 100 ms cannot happen on the board, so fill the queue by hand first.
  ASSERT_TRUE(hal::uartTryWrite("0123456789012345678901234567890\n", 32));
  app.onSample(hal::waitForSample());  // t = 0: the queue is full
  EXPECT_EQ(app.counters().linesDropped, 1u);
  EXPECT_EQ(app.counters().linesQueued, 0u);
  app.onSample(hal::waitForSample());  // t = 0.1 s: the 32 bytes have gone (33 ms)
  EXPECT_EQ(app.counters().linesQueued, 1u);
  EXPECT_EQ(app.counters().samples, 2u);
  const auto& t = board.finishTelemetry();
  ASSERT_EQ(t.records.size(), 1u);
  ASSERT_EQ(t.rejected.size(), 1u);  // the filler bytes, a line of their own
  EXPECT_EQ(t.rejected[0].text, "0123456789012345678901234567890");
  hal::host::attach(nullptr);
}

}  // namespace
