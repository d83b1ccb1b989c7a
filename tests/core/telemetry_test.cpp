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
// fits a sample period's line budget beside the longest checked telemetry line, with its check
// ("\tc:XXXX", 7 bytes, as in checked mode): else, in checked mode, it would never be sent and
// would block the replies behind it. Reference: the budget of 87 bytes (application.hpp) less
// the 37 of "r:5.00\ty:5.00\tu:5.00\tn:65535\tc:FFFF\r\n"; the boot line, sent before the first
// sample, may be 2 longer.
TEST(Application, EveryReplyLineFitsBesideTheLongestTelemetryLine) {
  ASSERT_EQ(std::string("r:5.00\ty:5.00\tu:5.00\tn:65535\tc:FFFF\r\n").size(),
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
  host.board.send(5.95, "half 600\n");
  host.steps(70);
  const auto t = host.board.finishTelemetry();
  // Without its "\r\n", with its check.
  const size_t budget = core::Application::kMaxReplyLine - 2 - core::kLineCheckBytes;
  std::set<std::string> seen;
  for (const auto& r : t.replies) {
    const std::string w = widest(r.text);
    EXPECT_LE(w.size(), budget + (r.text.rfind("#boot ", 0) == 0 ? 2 : 0))
        << r.text << " at its widest: " << w;
    seen.insert(telemetry::replyFields(r.text).at("tag"));
  }
  for (const char* tag : {"boot", "fw", "pi", "loop", "out", "ref", "sq", "cnt", "link", "ee", "sf",
                          "fault", "save", "defaults", "err"}) {
    EXPECT_TRUE(seen.count(tag)) << tag;
  }
  EXPECT_EQ(core::Application::kMaxReplyLine + core::kTelemetryLineMax,
            core::Application::kLineBudgetBytes);
  EXPECT_TRUE(t.rejected.empty());
}

// In checked mode the whole state, asked for under the state feedback in manual mode, arrives
// in the eleven periods after the one it was asked in: eleven lines, each with its check, one a
// period beside the checked telemetry line (two checked state lines never fit one period's budget
// together), none dropped.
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
    if (r.t > 3.05 && r.t < 4.25) state.insert(telemetry::replyFields(r.text).at("tag"));
  }
  EXPECT_EQ(state, (std::set<std::string>{"fw", "pi", "loop", "out", "ref", "sq", "cnt", "link",
                                          "ee", "sf", "fault"}));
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

namespace {

// The lines the board sent, as they came (checks included), with their times.
std::vector<telemetry::LineAssembler::Line> rawLines(const hal::host::Board& board) {
  telemetry::LineAssembler assembler;
  std::vector<telemetry::LineAssembler::Line> lines;
  for (const auto& b : board.transmitted()) {
    if (auto l = assembler.feed(b.byte, b.t)) {
      if (!l->text.empty() && l->text.back() == '\r') l->text.pop_back();
      if (!l->text.empty()) lines.push_back(*l);
    }
  }
  return lines;
}

std::vector<std::string> repliesFrom(const telemetry::Telemetry& t, double from, double to) {
  std::vector<std::string> out;
  for (const auto& r : t.replies) {
    if (r.t > from && r.t < to) out.push_back(r.text);
  }
  return out;
}

}  // namespace

// A line the sender never ended is dropped after a second without a byte (10 samples), so the
// next command is read alone: "k 1" then "?" 1.2 s later is the state; 0.5 s later the two are
// one line, "k 1?", refused as a k without its z0. Reference: the 1-s rule, the periods 0.1 s.
TEST(Application, ALineLeftUnendedIsDroppedAfterASecond) {
  test::HostApp host;
  host.board.send(1.02, "k 1");
  host.board.send(1.52, "?\n");
  host.board.send(3.02, "k 1");
  host.board.send(4.22, "?\n");
  host.steps(55);
  const auto t = host.board.finishTelemetry();
  const auto joined = repliesFrom(t, 1.52, 2.5);
  ASSERT_FALSE(joined.empty());
  EXPECT_EQ(joined.front(), "#err syntax k");
  const auto alone = repliesFrom(t, 4.22, 5.5);
  ASSERT_FALSE(alone.empty());
  EXPECT_EQ(alone.front().rfind("#fw lazo v=", 0), 0u) << alone.front();
  for (const auto& r : alone) EXPECT_EQ(r.rfind("#err", 0), std::string::npos) << r;
}

// At most one save a second (EEPROM wear: each is a write of a slot). Ten saves 0.3 s apart
// from 1.03 s, then one at 5.03 s; the rule (the next save taken 1.0..1.1 s after the last)
// takes the first on that grid at least a second after the last taken: 1.03, 2.23, 3.43, and
// 5.03; the other seven are refused busy. Each acknowledged within the half second a save takes.
TEST(Application, SavesAreTakenAtMostOneASecond) {
  test::HostApp host;
  for (int i = 0; i < 10; ++i) host.board.send(1.03 + 0.3 * i, "save\n");
  host.board.send(5.03, "save\n");
  host.steps(60);
  const auto t = host.board.finishTelemetry();
  std::vector<double> saved, refused;
  for (const auto& r : t.replies) {
    if (r.text.rfind("#ok save", 0) == 0) saved.push_back(r.t);
    if (r.text == "#err busy save") refused.push_back(r.t);
  }
  const std::vector<double> expected = {1.03, 2.23, 3.43, 5.03};
  ASSERT_EQ(saved.size(), expected.size());
  for (size_t i = 0; i < saved.size(); ++i) {
    EXPECT_GT(saved[i], expected[i]) << i;
    EXPECT_LT(saved[i] - expected[i], 0.5) << i;
  }
  EXPECT_EQ(refused.size(), 7u);
  std::printf("[ host ] 11 saves, 10 of them 0.3 s apart: %zu taken, %zu refused busy\n",
              saved.size(), refused.size());
}

// In checked mode every reply carries the check of a checked telemetry line, "\tc:" and the
// CRC-16/CCITT-FALSE of the bytes before it (crc16's check value is tested above); in plain mode
// none does. A reset of a board in checked mode sends its boot line checked (the board then
// restarts plain, and so does the state that follows it), so that a reader that takes only
// checked lines counts the reset.
TEST(Application, InCheckedModeEveryReplyCarriesTheCheck) {
  test::HostApp host;
  host.board.send(0.55, "aw none\n");
  host.board.send(1.05, "tm checked\n");
  host.board.send(1.55, "k 2.4 0.9\n");
  host.board.send(2.05, "?\n");
  host.board.send(3.55, "bogus\n");
  host.steps(40);
  host.reset(hal::ResetCause::kExternal);
  host.steps(20);
  const auto lines = rawLines(host.board);
  size_t checked = 0, plain = 0, boots = 0;
  bool afterSwitch = false, afterReset = false;
  for (const auto& l : lines) {
    afterSwitch = afterSwitch || l.text.find("\tn:") != std::string::npos ||
                  l.text.rfind("#ok link tm=checked", 0) == 0;
    if (l.text[0] != '#') continue;
    const size_t tab = l.text.find('\t');
    const bool hasCheck = tab != std::string::npos;
    if (hasCheck) {
      ASSERT_EQ(l.text.size(), tab + 7) << l.text;
      char crc[8];
      std::snprintf(crc, sizeof crc, "\tc:%04X", core::crc16(l.text.data(), tab));
      EXPECT_EQ(l.text.substr(tab), crc) << l.text;
    }
    if (l.text.rfind("#boot ", 0) == 0) {
      ++boots;
      // The first boot line plain (a power-on), the one after the reset checked.
      EXPECT_EQ(hasCheck, boots == 2) << l.text;
      afterReset = boots == 2;
      continue;
    }
    // Checked from the switch on, plain again after the reset.
    EXPECT_EQ(hasCheck, afterSwitch && !afterReset) << l.text;
    (hasCheck ? checked : plain) += 1;
  }
  EXPECT_EQ(boots, 2u);
  EXPECT_GE(checked, 13u);  // "k", the eleven state lines, "#err unknown"
  EXPECT_GE(plain, 2u);     // "aw", the state after the reset
  // The parser takes them back without their checks.
  const auto t = host.board.finishTelemetry();
  EXPECT_EQ(t.rejected.size(), 0u);
  EXPECT_EQ(t.rejectedReplies, 0u);
  for (const auto& r : t.replies) EXPECT_EQ(r.text.find('\t'), std::string::npos) << r.text;
}
