// Telemetry formatting against Arduino's Serial.print(float, 2) (round half up, two decimals).
#include "firmware/core/telemetry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include "firmware/core/application.hpp"
#include "firmware/core/crc16.hpp"
#include "hal/host/host_board.hpp"
#include "host/telemetry/telemetry_parser.hpp"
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

namespace {

// A reply line with every number at its widest: the 16-bit counters and CRCs 65535, volts 5.00,
// K 6.5535 (4 decimals, kMaxGain < 6.5535), z0 1.00000 (its range), the PWM limits 255..255.
std::string widest(const std::string& line) {
  std::string out;
  size_t at = 0;
  while (at < line.size()) {
    const size_t eq = line.find('=', at);
    if (eq == std::string::npos) break;
    const size_t key = line.rfind(' ', eq) + 1;
    const std::string name = line.substr(key, eq - key);
    size_t end = line.find(' ', eq);
    if (end == std::string::npos) end = line.size();
    out += line.substr(at, eq + 1 - at);
    const std::string value = line.substr(eq + 1, end - eq - 1);
    if (name == "u" || name == "r") {
      out += "5.00";
    } else if (name == "k") {
      out += "6.5535";
    } else if (name == "z") {
      out += "1.00000";
    } else if (name == "lim") {
      out += "255..255";
    } else if (value.find_first_not_of("0123456789") == std::string::npos) {
      out += "65535";
    } else {
      out += value;  // a name: the runs below bring out the longest ones
    }
    at = end;
  }
  return out + line.substr(at);
}

}  // namespace

// Every reply line, each number at its widest and each name at its longest (the state
// feedback, manual mode, the switch on the square wave, checked telemetry, a corrupt EEPROM),
// fits a sample period's line budget beside the longest checked telemetry line: else, in checked
// mode, it would never be sent and would block the replies behind it. Reference: the budget of
// 84 bytes (application.hpp) less the 38 that kTelemetryLineMax allows for
// "r:5.00\ty:5.00\tu:5.00\tn:65535\tc:FFFF\r\n".
TEST(Application, EveryReplyLineFitsBesideTheLongestTelemetryLine) {
  ASSERT_LE(std::string("r:5.00\ty:5.00\tu:5.00\tn:65535\tc:FFFF\r\n").size(),
            size_t(core::kTelemetryLineMax));
  core::Settings image = core::defaultSettings();
  image.controller.kind = core::ControllerKind::kStateFeedback;
  test::HostApp host({}, image);
  host.board.send(0.25, "tm checked\n");
  host.board.send(0.55, "u 5\n");
  host.board.send(0.85, "ref switch\n");
  host.board.send(1.15, "sf 1 2\n");  // refused: busy under the state feedback
  host.board.send(1.45, "defaults\n");
  host.board.send(1.75, "load\n");  // refused: no data
  host.board.send(2.05, "save\n");
  host.board.send(2.65, "clear\n");
  host.board.send(2.95, "ctl state-feedback\n");
  host.board.send(3.25, "tm checked\n");
  host.board.send(3.55, "aw conditional\n");
  host.board.send(3.85, "u 5\n");
  host.board.send(4.15, "?\n");
  host.steps(60);
  const auto t = host.board.finishTelemetry();
  const size_t budget = core::Application::kMaxReplyLine - 2;  // without its "\r\n"
  std::set<std::string> seen;
  for (const auto& r : t.replies) {
    const std::string w = widest(r.text);
    EXPECT_LE(w.size(), budget) << r.text << " at its widest: " << w;
    seen.insert(telemetry::replyFields(r.text).at("tag"));
  }
  for (const char* tag : {"boot", "fw", "pi", "loop", "out", "ref", "cnt", "link", "ee", "sf",
                          "fault", "save", "defaults", "err"}) {
    EXPECT_TRUE(seen.count(tag)) << tag;
  }
  EXPECT_EQ(core::Application::kMaxReplyLine + core::kTelemetryLineMax,
            core::Application::kLineBudgetBytes);
  EXPECT_TRUE(t.rejected.empty());
}

// In checked mode the whole state, asked for under the state feedback in manual mode, arrives
// within a second (ten lines, one or two a period beside the telemetry lines), none dropped.
TEST(Application, TheStateArrivesInCheckedMode) {
  core::Settings image = core::defaultSettings();
  image.controller.kind = core::ControllerKind::kStateFeedback;
  image.telemetry = core::TelemetryFormat::kChecked;
  test::HostApp host({}, image);
  host.board.send(2.05, "u 5\n");
  host.board.send(3.05, "?\n");
  host.steps(50);
  const auto t = host.board.finishTelemetry();
  std::set<std::string> state;
  for (const auto& r : t.replies) {
    if (r.t > 3.05 && r.t < 4.05) state.insert(telemetry::replyFields(r.text).at("tag"));
  }
  EXPECT_EQ(state, (std::set<std::string>{"fw", "pi", "loop", "out", "ref", "cnt", "link", "ee",
                                          "sf", "fault"}));
  EXPECT_EQ(t.records.size(), 50u);
  EXPECT_TRUE(t.rejected.empty());
}

// A save goes on at every wake-up of the loop, as on the UNO, where each byte the transmitter
// takes wakes it: acknowledged within the half second the simavr test allows
// (BenchLink.EveryCommandIsAnsweredWithWhatItChanged), not one EEPROM byte a sample period.
TEST(Application, ASaveIsAcknowledgedWithinHalfASecond) {
  test::HostApp host;
  host.board.send(1.03, "save\n");
  host.steps(30);
  const auto t = host.board.finishTelemetry();
  double at = -1;
  for (const auto& r : t.replies) {
    if (r.text.rfind("#ok save", 0) == 0) at = r.t;
  }
  ASSERT_GT(at, 1.03) << "no #ok save";
  EXPECT_LT(at - 1.03, 0.5);
  std::printf("[ host ] save acknowledged %.3f s after the command\n", at - 1.03);
}
