// Telemetry formatting against Arduino's Serial.print(float, 2) (round half up, two decimals).
#include "firmware/core/telemetry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "firmware/core/application.hpp"
#include "firmware/core/crc16.hpp"
#include "hal/host/host_board.hpp"
#include "tests/support/host_app.hpp"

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

TEST(Telemetry, ReferenceRoundsToTheNearestCentivolt) {
  // Every SignalQ1 value of 0..5 V (half ADC counts, 5/2046 V each) against the double rounding;
  // above 5 V it stays at 5 V.
  for (int16_t q = 0; q <= 2046; ++q) {
    EXPECT_EQ(core::centivoltsFromSignalQ1(q), uint16_t(std::floor(q * 500.0 / 2046 + 0.5 + 1e-9)))
        << q;
  }
  EXPECT_EQ(core::centivoltsFromSignalQ1(32767), 500);
}

// The bench link's volts (`ref 2.5`, `u 1.5`, in centivolts) into the loop's formats: the
// firmware's multiply-and-shift against the rounded divisions, exactly, over the whole range.
TEST(SignalFormat, CentivoltsToSignalAndPwmEqualTheRoundedDivisions) {
  for (int c = 0; c <= 500; ++c) {
    EXPECT_EQ(core::centivoltsToSignalQ1(uint16_t(c)), (c * 2046 + 250) / 500) << c;
    EXPECT_EQ(core::centivoltsToPwm(uint16_t(c)), (c * 51 + 50) / 100) << c;
  }
  EXPECT_EQ(core::centivoltsToSignalQ1(250), core::voltsToSignalQ1(2.5));
  EXPECT_EQ(core::centivoltsToPwm(500), 255);
}

TEST(Telemetry, ReferenceLevelsPrintAsTheSeedDoes) {
  EXPECT_EQ(core::centivoltsFromSignalQ1(core::kReferenceHighQ1), 350);
  EXPECT_EQ(core::centivoltsFromSignalQ1(core::kReferenceLowQ1), 100);
  EXPECT_EQ(core::centivoltsFromSignalQ1(-5), 0);
}

TEST(Telemetry, FullQueueDropsWholeLinesAndCountsThem) {
  // A slow UART (1200 baud, 8.3 ms a byte) behind the boot line, the rest of the queue filled by
  // hand 0.1 s before the first sample: 12 bytes have gone by then, too few for the sample's
  // line, which is dropped whole and counted; the loop keeps running, and 0.1 s later there is
  // room (24 bytes gone).
  hal::host::BoardConfig config;
  config.uartBaud = 1200;
  test::HostApp host(config);
  const uint8_t room = hal::uartTxSpace();
  ASSERT_GT(room, 1);
  const std::string filler =
      std::string("0123456789012345678901234567890123456789").substr(0, room - 1) + "\n";
  ASSERT_TRUE(hal::uartTryWrite(filler.data(), uint8_t(filler.size())));
  host.step();  // t = 0: the queue is full
  EXPECT_EQ(host.app->counters().linesDropped, 1u);
  host.step();  // t = 0.1 s
  EXPECT_EQ(host.app->counters().linesDropped, 1u);
  const auto t = host.board.finishTelemetry();
  ASSERT_GE(t.records.size(), 1u);
  ASSERT_EQ(t.rejected.size(), 1u);  // the filler bytes, a line of their own
  EXPECT_EQ(t.rejected[0].text, filler.substr(0, filler.size() - 1));
}

TEST(Telemetry, CheckedLineCarriesSequenceAndCrc) {
  char buf[core::kTelemetryLineMax];
  const uint8_t n = core::formatCheckedTelemetryLine(buf, 350, 349, 100, 65535);
  const std::string line(buf, n);
  EXPECT_EQ(line.substr(0, 31), "r:3.50\ty:3.49\tu:1.00\tn:65535\tc:");
  EXPECT_EQ(line.size(), 37u);
  EXPECT_LE(line.size(), size_t(core::kTelemetryLineMax));
  // CRC-16/CCITT-FALSE of the bytes before "\tc:", computed here bit by bit from the polynomial.
  uint16_t crc = 0xFFFF;
  for (char c : line.substr(0, 28)) {
    crc ^= uint16_t(uint8_t(c)) << 8;
    for (int b = 0; b < 8; ++b)
      crc = (crc & 0x8000) ? uint16_t((crc << 1) ^ 0x1021) : uint16_t(crc << 1);
  }
  char hex[5];
  std::snprintf(hex, sizeof hex, "%04X", crc);
  EXPECT_EQ(line.substr(31, 4), hex);
  EXPECT_EQ(line.substr(35), "\r\n");
}

TEST(Crc16, CheckValueOfTheStandard) {
  // CRC-16/CCITT-FALSE's catalogued check value.
  EXPECT_EQ(core::crc16("123456789", 9), 0x29B1);
}

TEST(Fletcher16, SumsModulo255AsTheTextbookDefinition) {
  // Against Fletcher's sums computed with %, from the same non-zero start (0x5A, 0xA5); the
  // firmware's ones' complement bytes may hold 255 for 0, the same residue.
  uint8_t data[16];
  uint32_t seed = 12345;
  for (int trial = 0; trial < 2000; ++trial) {
    for (uint8_t& byte : data) {
      seed = seed * 1103515245u + 12345u;
      byte = trial < 2 ? uint8_t(trial * 255) : uint8_t(seed >> 16);  // all 0, all 255, random
    }
    unsigned a = 0x5A, b = 0xA5;
    for (uint8_t byte : data) {
      a = (a + byte) % 255;
      b = (b + a) % 255;
    }
    const uint16_t check = core::fletcher16(data, sizeof data);
    EXPECT_EQ((check & 0xFF) % 255, a) << trial;
    EXPECT_EQ((check >> 8) % 255, b) << trial;
  }
}

}  // namespace

namespace {

std::vector<std::string> bootLines(const telemetry::Telemetry& t) {
  std::vector<std::string> boots;
  for (const auto& r : t.replies) {
    if (r.text.rfind("#boot", 0) == 0) boots.push_back(r.text);
  }
  return boots;
}

}  // namespace

// The retained bytes carry the loop over an external reset on the host as on the AVR: the boot
// line after it says start=warm. (The host pads the struct after its check, which the check
// must not cover, and its bytes are not aligned for the struct: they are copied, not cast.)
TEST(Application, AnExternalResetStartsWarmFromTheRetainedBytes) {
  test::HostApp host;
  host.steps(20);
  host.reset(hal::ResetCause::kExternal);
  host.steps(5);
  const auto boots = bootLines(host.board.finishTelemetry());
  ASSERT_EQ(boots.size(), 2u);
  EXPECT_NE(boots[0].find("reset=power-on start=cold"), std::string::npos) << boots[0];
  EXPECT_NE(boots[1].find("reset=external start=warm"), std::string::npos) << boots[1];
}

// The reply lines as long as they get: the state feedback's state and the acknowledgement of a
// manual output under it ("#ok loop ctl=state-feedback mode=manual u=5.00 lim=0..255", 57
// characters and the line end). Each goes out whole; under the sanitizers a line longer than the
// buffer formatReply writes into is a stack-buffer-overflow.
TEST(Application, TheLongestReplyLinesGoOutWhole) {
  core::Settings image = core::defaultSettings();
  image.controller.kind = core::ControllerKind::kStateFeedback;
  test::HostApp host({}, image);
  host.board.send(0.25, "u 5\n?\n");
  host.steps(40);
  const auto t = host.board.finishTelemetry();
  std::vector<std::string> replies;
  for (const auto& r : t.replies) replies.push_back(r.text);
  const auto has = [&replies](const std::string& text) {
    return std::find(replies.begin(), replies.end(), text) != replies.end();
  };
  EXPECT_TRUE(has("#ok loop ctl=state-feedback mode=manual u=5.00 lim=0..255"));
  EXPECT_TRUE(has("#loop ctl=state-feedback mode=manual u=5.00 lim=0..255"));
  EXPECT_TRUE(t.rejected.empty());
}
