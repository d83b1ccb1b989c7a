// Command replies against the telemetry: the production .hex in simavr, commands sent at 9600 baud
// while the loop runs. A reply never delays or drops a telemetry line: the replies go out after
// the sample's line and within the period's line budget (firmware/core/application.hpp).
// References: the same run without commands (exact equality: `?` changes nothing in the loop) and
// the host-native run with the same commands (one ADC count, two PWM counts, as
// Hil.SameTelemetry*).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>

#include "host/hil/simavr_board.hpp"
#include "host/sim/host_run.hpp"
#include "tests/support/answer_count.hpp"

namespace {

using namespace lazo;

class ReplyBudget : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string hex = hil::defaultFirmwarePath();
    ASSERT_TRUE(std::ifstream(hex).good()) << "the firmware " << hex << " is missing";
  }
};

// simavr 1.6 times a 9600-baud byte at 18,311 cycles (it counts a parity bit): 1.144 ms.
constexpr double kByteSeconds = 18311.0 / hil::kCpuHz;

size_t countReplies(const telemetry::Telemetry& t, const std::string& prefix) {
  return size_t(std::count_if(t.replies.begin(), t.replies.end(), [&](const auto& line) {
    return line.text.compare(0, prefix.size(), prefix) == 0;
  }));
}

// The lines of a run with commands against the same run without: the same values (the UART
// interrupts after a sample move the PWM write by a few cycles, and the plant integrates the real
// waveform, so an ADC code at a boundary may flip: one count, two PWM counts), and the same
// instants: every line ends when it would without commands (plain lines have one length, so a
// reply sent before a line would push its end by that reply's bytes).
void expectSameLines(const telemetry::Telemetry& quiet, const telemetry::Telemetry& busy,
                     bool sameValues = true) {
  ASSERT_EQ(quiet.records.size(), busy.records.size());
  double worstShift = 0;
  for (size_t k = 0; k < quiet.records.size(); ++k) {
    const auto& x = quiet.records[k];
    const auto& y = busy.records[k];
    if (sameValues) {
      EXPECT_EQ(x.r, y.r) << k;
      EXPECT_LE(std::fabs(x.y - y.y), 0.0101) << k;
      EXPECT_LE(std::fabs(x.u - y.u), 0.0201) << k;
    }
    worstShift = std::max(worstShift, std::fabs(x.t - y.t));
  }
  EXPECT_LT(worstShift, kByteSeconds) << "a telemetry line left later than without commands";
  ::testing::Test::RecordProperty("worst_line_shift_us", int(std::lround(worstShift * 1e6)));
}

TEST_F(ReplyBudget, StateRequestsLeaveTheTelemetryUntouched) {
  sim::Scenario quiet;  // the seed's 48-s square wave
  sim::Scenario asked = quiet;
  // `?` every second from 1.5 s (the boot state is out by then), at every phase of the sample
  // period (13 ms steps), some of them in bursts of three, each answered by the whole state
  // (seven lines or more, more bytes than one period's budget leaves beside a line).
  size_t requests = 0;
  for (int k = 0; k < 45; ++k) {
    const double t = 1.5 + k + 0.013 * (k % 8);
    asked.sends.push_back({t, k % 5 == 0 ? "?\n?\r\n?\n" : "?\n"});
    ++requests;
  }
  const auto a = hil::runHil(hil::hilConfigFor(quiet));
  const auto b = hil::runHil(hil::hilConfigFor(asked));
  ASSERT_EQ(a.telemetry.records.size(), 480u);
  ASSERT_EQ(b.telemetry.records.size(), 480u);  // none dropped
  EXPECT_TRUE(b.telemetry.rejected.empty());
  expectSameLines(a.telemetry, b.telemetry);
  // Every request answered with the whole state (a burst's later `?` restarts the state before
  // its last line: one whole state a burst), after the boot state. Each `?` of the 63 sent is
  // answered once: by a state ("#fw" first), or, when the answer to the one before has not
  // begun yet (it would share it), refused busy, which the counter bad= counts; the counters
  // report no dropped line and no missed sample.
  EXPECT_EQ(countReplies(b.telemetry, "#sf "), requests + 1) << "whole states sent";
  EXPECT_EQ(countReplies(b.telemetry, "#fw ") + countReplies(b.telemetry, "#err busy ?"),
            45u + 2 * 9u);  // bursts of three at k = 0, 5, .. 40
  size_t counterLines = 0, linkLines = 0, refusedSoFar = 0;
  for (const auto& line : b.telemetry.replies) {
    const auto fields = telemetry::replyFields(line.text);
    refusedSoFar += line.text == "#err busy ?";
    if (line.text.compare(0, 5, "#cnt ") == 0) {
      ++counterLines;
      EXPECT_EQ(fields.at("drop"), "0") << line.text;
      EXPECT_EQ(fields.at("miss"), "0") << line.text;
    } else if (line.text.compare(0, 6, "#link ") == 0) {
      ++linkLines;
      EXPECT_EQ(fields.at("bad"), std::to_string(refusedSoFar)) << line.text;
    }
  }
  EXPECT_GE(counterLines, requests);
  EXPECT_GE(linkLines, requests);
}

// The last value of a counter of the state: drop and miss on "#cnt", rx and bad on "#link".
uint32_t lastCounter(const telemetry::Telemetry& t, const std::string& field) {
  const std::string head = field == "rx" || field == "bad" ? "#link " : "#cnt ";
  uint32_t value = 0;
  for (const auto& line : t.replies) {
    if (line.text.compare(0, head.size(), head) == 0) {
      value = uint32_t(std::stoul(telemetry::replyFields(line.text).at(field)));
    }
  }
  return value;
}

// Commands that change the loop, with state requests among them; the checked format numbers the
// lines, so a missing one shows as a sequence gap.
const char* const kCommands[] = {
    "tm checked", "?",    "k 1.8 0.95", "ref 2.5",         "?",       "aw clamp-state",
    "u 2.0",      "auto", "ref switch", "k 1.5996 0.9594", "aw none", "?"};
constexpr size_t kChanges = 9;  // the commands above other than `?`: one "#ok" each

TEST_F(ReplyBudget, CommandsOneAfterAnotherAreAllAnsweredAndNoLineIsLost) {
  sim::Scenario s;
  s.duration = 30;
  // One command every 120 ms, faster than the 100-ms sample: the acknowledgements queue up. The
  // starts are chosen so that no command's last byte lands within 5 ms of a guard window at
  // either board's byte time (10 bits on the host, 11 in simavr 1.6): there a command would run
  // one period later in one board than in the other.
  size_t sent = 0;
  for (double t0 : {0.31, 7.26, 14.61, 21.06}) {
    for (size_t i = 0; i < sizeof kCommands / sizeof *kCommands; ++i) {
      s.sends.push_back({t0 + 0.12 * double(i), std::string(kCommands[i]) + "\n"});
      ++sent;
    }
  }
  const auto hil = hil::runHil(hil::hilConfigFor(s));
  ASSERT_EQ(hil.telemetry.records.size(), 300u);  // one line a sample, none dropped
  EXPECT_TRUE(hil.telemetry.rejected.empty());
  EXPECT_EQ(hil.telemetry.sequenceGaps(), 0u);
  EXPECT_GT(hil.telemetry.checkedLines, 290u);
  EXPECT_EQ(countReplies(hil.telemetry, "#ok "), 4 * kChanges);
  EXPECT_EQ(countReplies(hil.telemetry, "#err"), 0u);
  EXPECT_EQ(lastCounter(hil.telemetry, "drop"), 0u);
  EXPECT_EQ(lastCounter(hil.telemetry, "bad"), 0u);
  // The host-native run with the same commands: the same lines, within one ADC count (y) and
  // one PWM count (u), and the same replies.
  const auto host = sim::runHostNative(s).telemetry;
  EXPECT_EQ(countReplies(host, "#ok "), countReplies(hil.telemetry, "#ok "));
  ASSERT_EQ(host.records.size(), hil.telemetry.records.size());
  for (size_t k = 0; k < host.records.size(); ++k) {
    const auto& a = host.records[k];
    const auto& b = hil.telemetry.records[k];
    EXPECT_EQ(a.r, b.r) << k;
    EXPECT_LE(std::fabs(a.y - b.y), 0.0101) << k;
    EXPECT_LE(std::fabs(a.u - b.u), 0.0201) << k;
  }
}

TEST_F(ReplyBudget, BackToBackFloodDropsCommandsNeverTelemetry) {
  // Commands that keep the reference and the plain format, back to back at the full 9600 baud:
  // more than the reply slots hold, so some are dropped, by design, each counted in an "#err busy
  // N" line; the telemetry loses nothing and no line leaves later than in the same run without
  // commands.
  const char* const flood[] = {
      "?", "k 1.5996 0.9594", "aw none",    "?",    "ref switch", "auto", "k 1.5996 0.9594",
      "?", "aw none",         "ref switch", "auto", "?"};
  std::string burst;
  for (const char* c : flood) burst += std::string(c) + "\n";
  sim::Scenario quiet;
  quiet.duration = 30;
  sim::Scenario s = quiet;
  for (double t : {1.53, 7.25, 14.61, 21.07}) s.sends.push_back({t, burst});
  const auto hil = hil::runHil(hil::hilConfigFor(s));
  ASSERT_EQ(hil.telemetry.records.size(), 300u);
  EXPECT_TRUE(hil.telemetry.rejected.empty());
  EXPECT_EQ(lastCounter(hil.telemetry, "drop"), 0u);
  EXPECT_EQ(lastCounter(hil.telemetry, "miss"), 0u);
  EXPECT_EQ(lastCounter(hil.telemetry, "rx"), 0u);  // no received byte lost
  // Every command answered or counted as dropped: the flood overran the slots.
  const auto c = test::countAnswers(hil.telemetry.replies);
  EXPECT_GT(c.answers, 0u);
  EXPECT_GT(c.dropped, 0u);
  EXPECT_EQ(c.answers + c.dropped, 4 * sizeof flood / sizeof *flood);
  EXPECT_EQ(lastCounter(hil.telemetry, "bad"), c.dropped + c.refusals);
  // Each acknowledged command restarts the PI bumplessly from the output in use (its state
  // rounded to a whole count), so the values drift from the quiet run's; the instants may not.
  expectSameLines(hil::runHil(hil::hilConfigFor(quiet)).telemetry, hil.telemetry, false);
}

}  // namespace
