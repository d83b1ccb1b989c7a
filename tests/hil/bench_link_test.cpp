// The bench link against the production .hex in simavr: commands sent on the board's receive line
// at simulated times through the harness (scripted sends, resets, EEPROM images), and the host
// commands (`lazo hil --pty`, `lazo step-test`, `lazo design --plant`, `lazo tune`) through the
// pty. Every figure asserted comes from simulated time; the pty tests pace the simulator but
// compare only what the board sent, sample by sample.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "firmware/core/settings_store.hpp"
#include "host/board/bench_link.hpp"
#include "host/board/serial_port.hpp"
#include "host/hil/hil_timing.hpp"
#include "host/hil/simavr_board.hpp"
#include "host/lti/transfer_function.hpp"
#include "host/plant/rc_ladder.hpp"
#include "host/record/firmware_image.hpp"
#include "host/record/record_json.hpp"
#include "host/sim/edge_report.hpp"
#include "host/sim/host_run.hpp"
#include "host/telemetry/telemetry_parser.hpp"
#include "tests/support/answer_count.hpp"
#include "tests/support/background_lazo.hpp"
#include "tests/support/wait_for_line.hpp"

#ifndef LAZO_BINARY
#error "LAZO_BINARY names the lazo executable"
#endif

namespace {

using namespace lazo;
namespace fs = std::filesystem;
using Fields = std::map<std::string, std::string>;

class BenchLink : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string hex = hil::defaultFirmwarePath();
    ASSERT_TRUE(std::ifstream(hex).good())
        << "the firmware " << hex << " is missing: the HIL tests need the AVR build";
  }
  static hil::HilResult run(const sim::Scenario& s) { return hil::runHil(hil::hilConfigFor(s)); }
};

sim::Scenario scenario(double duration, std::vector<sim::TimedBytes> sends = {}) {
  sim::Scenario s;
  s.duration = duration;
  s.sends = std::move(sends);
  return s;
}

// The replies (lines starting '#') at or after t, as fields.
std::vector<Fields> repliesAfter(const telemetry::Telemetry& tm, double t) {
  std::vector<Fields> out;
  for (const auto& line : tm.replies) {
    if (line.t >= t) out.push_back(telemetry::replyFields(line.text));
  }
  return out;
}

// The first reply line after t with this tag (and "#ok " when ok); fails the test when none.
Fields firstReply(const telemetry::Telemetry& tm, double t, const std::string& tag, bool ok,
                  double* at = nullptr) {
  for (const auto& line : tm.replies) {
    if (line.t < t) continue;
    auto f = telemetry::replyFields(line.text);
    if (f["tag"] == tag && (f.count("ok") > 0) == ok) {
      if (at) *at = line.t;
      return f;
    }
  }
  ADD_FAILURE() << "no " << (ok ? "#ok " : "#") << tag << " reply after t = " << t;
  return {};
}

// What the board reports for `k K z0`, computed in double from the record's definition
// (controller_record.hpp): g0 = round(K 255 32768 / 1023) (GainQ15), g1 = -round(g0 z0), and
// back: K = g0 1023 / (255 32768) to 4 decimals, z0 = -g1 / g0 to 5.
std::string reportedGain(double k) {
  const double g0 = std::round(k * 255 * 32768 / 1023);
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.4f", g0 * 1023 / (255.0 * 32768));
  return buf;
}
std::string reportedZero(double k, double z) {
  const double g0 = std::round(k * 255 * 32768 / 1023);
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.5f", std::round(g0 * z) / g0);
  return buf;
}
// The manual output as reported: the PWM count round(U 255 / 5), back in volts to 2 decimals.
std::string reportedManual(double u) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.2f", std::round(u * 255 / 5) * 5 / 255);
  return buf;
}
// The image's own PI (its descriptor), as the board reports it.
std::pair<std::string, std::string> imagePi() {
  const auto d = record::requireDescriptor(record::readFirmwareImage(hil::defaultFirmwarePath()));
  const double g0 = d.defaults.controller.piG0Q15, g1 = d.defaults.controller.piG1Q15;
  char k[16], z[16];
  std::snprintf(k, sizeof k, "%.4f", g0 * 1023 / (255.0 * 32768));
  std::snprintf(z, sizeof z, "%.5f", -g1 / g0);
  return {k, z};
}

core::Settings settingsWithGain(double k, double z) {
  core::Settings s = core::defaultSettings();
  const auto pi = record::piRecord(k, z);
  s.controller.piG0Q15 = pi.piG0Q15;
  s.controller.piG1Q15 = pi.piG1Q15;
  return s;
}

// One command a second; each answered within the sample period after it arrived (the reply
// follows that sample's telemetry line). In checked telemetry (switched on first) the replies
// share each period's line budget with the longer checked lines.
void expectEveryCommandAnswered(bool checked) {
  struct Case {
    std::string line, tag;
    Fields expect;
  };
  std::vector<Case> cases = {
      {"k 2.4000 0.95940",
       "pi",
       {{"k", reportedGain(2.4)}, {"z", reportedZero(2.4, 0.9594)}, {"aw", "none"}}},
      {"aw clamp-state", "pi", {{"k", reportedGain(2.4)}, {"aw", "clamp-state"}}},
      {"ref 2.50", "ref", {{"src", "fixed"}, {"now", "fixed"}, {"r", "2.50"}}},
      {"ref square", "ref", {{"src", "square"}, {"now", "square"}}},
      {"u 1.50", "out", {{"mode", "manual"}, {"u", reportedManual(1.5)}}},
      {"auto", "out", {{"mode", "auto"}}},
      {"tm checked", "link", {{"tm", "checked"}}},
      {"tm plain", "link", {{"tm", "plain"}}},
      {"ctl state-feedback", "loop", {{"ctl", "state-feedback"}, {"lim", "0..255"}}},
      {"ctl pi", "loop", {{"ctl", "pi"}}},
      {"sf 13 9000", "sf", {}},
      {"clear", "fault", {{"f", "none"}}},
      {"save", "save", {{"slot", "0"}, {"seq", "1"}}},
      {"defaults", "defaults", {}},
      {"load", "load", {{"slot", "0"}, {"seq", "1"}}},
      {"ref switch", "ref", {{"src", "switch"}, {"now", "square"}}},
  };
  std::vector<sim::TimedBytes> sends;
  if (checked) {
    cases.erase(std::remove_if(cases.begin(), cases.end(),
                               [](const Case& c) { return c.line == "tm plain"; }),
                cases.end());
    sends.push_back({0.5, "tm checked\n"});
  }
  for (size_t i = 0; i < cases.size(); ++i) sends.push_back({1.0 + i, cases[i].line + "\n"});
  // Refusals: unknown word, bad syntax, out of range, too long; then the state.
  const std::vector<std::pair<std::string, std::string>> refusals = {{"bogus", "unknown"},
                                                                     {"k 2.4", "syntax"},
                                                                     {"k 9.0 0.5", "range"},
                                                                     {std::string(40, 'x'), "long"},
                                                                     {"u 5.01", "range"}};
  const double refuseAt = 1.0 + cases.size();
  for (size_t i = 0; i < refusals.size(); ++i) {
    sends.push_back({refuseAt + i, refusals[i].first + "\n"});
  }
  const double stateAt = refuseAt + refusals.size();
  sends.push_back({stateAt, "?\n"});
  const auto r = hil::runHil(hil::hilConfigFor(scenario(stateAt + 2, sends)));
  for (size_t i = 0; i < cases.size(); ++i) {
    double at = 0;
    Fields f = firstReply(r.telemetry, 1.0 + i, cases[i].tag, true, &at);
    EXPECT_LT(at - (1.0 + i), cases[i].line == "save" ? 0.5 : 0.2) << cases[i].line;
    for (const auto& [key, value] : cases[i].expect) {
      EXPECT_EQ(f[key], value) << cases[i].line << ": " << key;
    }
  }
  for (size_t i = 0; i < refusals.size(); ++i) {
    double at = 0;
    Fields f = firstReply(r.telemetry, refuseAt + i, "err", false, &at);
    EXPECT_LT(at - (refuseAt + i), 0.2) << refusals[i].first;
    EXPECT_TRUE(f.count(refusals[i].second)) << refusals[i].first;
  }
  // The state: ten lines; the settings as `load` brought them back (saved after "aw").
  const auto state = repliesAfter(r.telemetry, stateAt);
  std::map<std::string, Fields> lines;
  for (const auto& f : state) lines[f.at("tag")] = f;
  for (const char* tag :
       {"fw", "pi", "loop", "out", "ref", "sq", "cnt", "link", "ee", "sf", "fault"}) {
    EXPECT_TRUE(lines.count(tag)) << tag;
  }
  EXPECT_EQ(lines["pi"]["k"], reportedGain(2.4));
  EXPECT_EQ(lines["pi"]["aw"], "clamp-state");
  EXPECT_EQ(lines["ee"]["status"], "loaded");
  EXPECT_EQ(lines["cnt"]["drop"], "0");
  EXPECT_EQ(lines["link"]["bad"], std::to_string(refusals.size()));
  EXPECT_EQ(lines["link"]["tm"], checked ? "checked" : "plain");
  EXPECT_EQ(r.telemetry.rejected.size(), 0u);
  EXPECT_EQ(r.telemetry.records.size(), size_t(std::lround((stateAt + 2) * 10)));
}

TEST_F(BenchLink, EveryCommandIsAnsweredWithWhatItChanged) {
  expectEveryCommandAnswered(false);
}

TEST_F(BenchLink, EveryCommandIsAnsweredInCheckedTelemetry) {
  expectEveryCommandAnswered(true);
}

TEST_F(BenchLink, GainChangeMidRunAsTheHostNativeRunPredicts) {
  // K 1.5996 -> 2.4 at 15.05 s (between the 12-s and 18-s edges): the host-native run with the
  // same send is the reference, line by line within one ADC count (one PWM count for u).
  const auto s = scenario(36, {{15.05, "k 2.4000 0.95940\n"}});
  const auto hil = run(s);
  const auto host = sim::runHostNative(s);
  const auto plain = run(scenario(36));
  const auto& a = hil.telemetry.records;
  const auto& b = host.telemetry.records;
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_DOUBLE_EQ(a[k].r, b[k].r) << k;
    EXPECT_LE(std::fabs(a[k].y - b[k].y), 0.0101) << "line " << k;
    EXPECT_LE(std::fabs(a[k].u - b[k].u), 0.0201) << "line " << k;
  }
  // The change shows: identical before the command, a different response after the next edge.
  double differs = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    if (k < 150) {
      EXPECT_EQ(a[k].u, plain.telemetry.records[k].u) << k;
    }
    if (k > 181) differs = std::max(differs, std::fabs(a[k].u - plain.telemetry.records[k].u));
  }
  EXPECT_GT(differs, 0.2) << "a 50 % higher gain moves u after the edge";
  std::printf(
      "[ bench-link ] gain change at 15.05 s: largest u difference from the unchanged run "
      "%.2f V; simavr and host-native agree line by line\n",
      differs);
  double at = 0;
  EXPECT_EQ(firstReply(hil.telemetry, 15.0, "pi", true, &at)["k"], reportedGain(2.4));
  EXPECT_LT(at, 15.2);
}

TEST_F(BenchLink, ManualModeHoldsTheOutputAndReturnsWithoutABump) {
  const double manualAt = 14.05, autoAt = 20.05;
  const auto s = scenario(30, {{manualAt, "u 2.00\n"}, {autoAt, "auto\n"}});
  const auto hil = run(s);
  const auto host = sim::runHostNative(s);
  const auto& a = hil.telemetry.records;
  const auto& b = host.telemetry.records;
  ASSERT_EQ(a.size(), b.size());
  size_t first = 0, back = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_LE(std::fabs(a[k].y - b[k].y), 0.0101) << "line " << k;
    EXPECT_LE(std::fabs(a[k].u - b[k].u), 0.0201) << "line " << k;
    if (a[k].t > manualAt + 0.1 && a[k].t < autoAt) {
      EXPECT_DOUBLE_EQ(a[k].u, 2.00) << "held at t = " << a[k].t;  // 2.00 V is PWM 102 exactly
      if (!first) first = k;
    }
    if (!back && a[k].t > autoAt) back = k;
  }
  ASSERT_GT(first, 0u);
  ASSERT_GT(back, 0u);
  // Bumpless: at the first sample after `auto` the PI goes on from the held output,
  // u = u_held + K (e(k) - z0 e(k-1)) with e(k-1) taken as this sample's error, so u moves by
  // K (1 - z0) |e| (plus a PWM count and the print's rounding), not by K |e| as a restart from
  // u = 0 or a stale state would.
  EXPECT_DOUBLE_EQ(a[back - 1].u, 2.00);
  const double e = a[back].r - a[back].y;
  const double bound = 1.5996 * (1 - 0.9594) * std::fabs(e) + 0.03;
  EXPECT_LE(std::fabs(a[back].u - 2.00), bound) << "e = " << e;
  EXPECT_GT(std::fabs(e), 0.5) << "the return must be tested with a real error";
}

TEST_F(BenchLink, SavedSettingsSurviveAReset) {
  const auto s =
      scenario(8, {{1.05, "k 2.2000 0.95000\n"}, {2.05, "aw conditional\n"}, {3.05, "save\n"}});
  sim::Scenario withReset = s;
  withReset.resets = {5.0};
  const auto r = run(withReset);
  EXPECT_EQ(r.resets, 1u);
  const Fields ack = firstReply(r.telemetry, 3.0, "save", true);
  EXPECT_EQ(ack.at("slot"), "0");
  // After the reset the board prints its state by itself: the saved settings.
  const Fields boot = firstReply(r.telemetry, 5.0, "boot", false);
  EXPECT_EQ(boot.at("reset"), "external");
  EXPECT_EQ(firstReply(r.telemetry, 5.0, "pi", false).at("k"), reportedGain(2.2));
  EXPECT_EQ(firstReply(r.telemetry, 5.0, "pi", false).at("z"), reportedZero(2.2, 0.95));
  EXPECT_EQ(firstReply(r.telemetry, 5.0, "pi", false).at("aw"), "conditional");
  const Fields ee = firstReply(r.telemetry, 5.0, "ee", false);
  EXPECT_EQ(ee.at("status"), "loaded");
  EXPECT_EQ(ee.at("seq"), "1");
}

TEST_F(BenchLink, AResetInTheMiddleOfASaveKeepsTheLastGoodSettings) {
  // The board has K 2.0 saved (slot 0, sequence 1); it is told K 2.6 and to save, and powered
  // off and on at instants before, during and after the EEPROM write (a power cycle: the live
  // settings in RAM are lost, the board starts from its EEPROM). It must come back with one of
  // the two records, never the defaults nor a corrupt status.
  sim::Scenario base = scenario(6, {{1.05, "k 2.6000 0.95940\n"}, {2.0, "save\n"}});
  base.saved = settingsWithGain(2.0, 0.9594);
  double ackAt = 0;
  {
    const auto r = run(base);
    firstReply(r.telemetry, 2.0, "save", true, &ackAt);
    ASSERT_GT(ackAt, 2.0);
  }
  int old = 0, fresh = 0;
  std::vector<double> instants;
  for (double t = 2.0; t < ackAt + 0.15; t += 0.004) instants.push_back(t);
  for (double t : instants) {
    sim::Scenario s = base;
    s.powerCycles = {t};
    const auto r = run(s);
    const Fields pi = firstReply(r.telemetry, t, "pi", false);
    const Fields ee = firstReply(r.telemetry, t, "ee", false);
    EXPECT_EQ(ee.at("status"), "loaded") << "reset at " << t;
    const std::string k = pi.at("k");
    const std::string oldK = reportedGain(2.0), newK = reportedGain(2.6);
    EXPECT_TRUE(k == oldK || k == newK) << "reset at " << t << ": K " << k;
    if (k == oldK) {
      ++old;
      // Sequence 1, or 2 when the reset came before the `save` was read: the board then saved
      // its own (old) settings into the other slot.
      EXPECT_TRUE(ee.at("seq") == "1" || (ee.at("seq") == "2" && ee.at("slot") == "1"))
          << t << ": seq " << ee.at("seq");
    } else {
      ++fresh;
      EXPECT_EQ(ee.at("seq"), "2") << t;
      EXPECT_EQ(ee.at("slot"), "1") << t;
    }
    // Once acknowledged, the new record is what the board keeps.
    if (t > ackAt) {
      EXPECT_EQ(k, newK) << "reset at " << t << " after the ack at " << ackAt;
    }
  }
  EXPECT_GT(old, 1) << "some resets must land before the write completed";
  EXPECT_GT(fresh, 1);
  std::printf(
      "[ bench-link ] reset during save: %zu instants every 4 ms from 2.000 s (save sent) "
      "to %.3f s (ack %.3f s): %d kept the old record, %d the new\n",
      instants.size(), instants.back(), ackAt, old, fresh);
}

TEST_F(BenchLink, ACorruptOrBlankEepromStartsTheDefaultsAndSaysSo) {
  const auto state = [](const hil::HilResult& r) {
    std::map<std::string, Fields> lines;
    for (const auto& f : repliesAfter(r.telemetry, -1)) lines[f.at("tag")] = f;
    return lines;
  };
  {
    hil::HilConfig c = hil::hilConfigFor(scenario(1.5));
    const auto saved = record::eepromWith(settingsWithGain(2.0, 0.9594));
    c.eeprom.assign(saved.begin(), saved.end());
    c.eeprom[offsetof(core::EepromSlot, settings) + 6] ^= 0x40;  // inside slot 0's record
    auto lines = state(hil::runHil(c));
    EXPECT_EQ(lines["ee"]["status"], "corrupt");
    EXPECT_EQ(lines["ee"]["slot"], "-1");
    EXPECT_EQ(lines["pi"]["k"], imagePi().first);  // the image's defaults
    EXPECT_EQ(lines["pi"]["z"], imagePi().second);
  }
  {
    auto lines = state(run(scenario(1.5)));
    EXPECT_EQ(lines["ee"]["status"], "blank");
    EXPECT_EQ(lines["pi"]["k"], imagePi().first);
  }
  {
    sim::Scenario s = scenario(1.5);
    s.saved = settingsWithGain(2.0, 0.9594);
    auto lines = state(run(s));
    EXPECT_EQ(lines["ee"]["status"], "loaded");
    EXPECT_EQ(lines["pi"]["k"], reportedGain(2.0));
  }
}

TEST_F(BenchLink, AMinuteOfGarbageAtFullRateChangesNothing) {
  // 60 s of bytes at simavr's 9600 baud (one byte every 18,311 cycles), no letter and no '?' so
  // that no line can be a command: digits, blanks, punctuation, control and 8-bit bytes, lines of
  // every length (some beyond the 32-byte limit).
  std::mt19937 rng(7);
  std::string flood;
  const size_t bytes = size_t(60.0 * 16e6 / 18311);
  while (flood.size() < bytes) {
    if (rng() % 24 == 0) {
      flood += rng() % 2 ? "\n" : "\r\n";
      continue;
    }
    char c;
    do {
      c = char(rng() % 256);
    } while ((c >= 'a' && c <= 'z') || c == '?' || c == '\n');
    flood += c;
  }
  flood += '\n';  // the last line of garbage ends before the state is asked for
  const double duration = 64;
  const auto quiet = run(scenario(duration, {{62.5, "?\n"}}));
  const auto noisy = run(scenario(duration, {{1.0, flood}, {62.5, "?\n"}}));
  const auto& a = noisy.telemetry.records;
  const auto& b = quiet.telemetry.records;
  ASSERT_EQ(a.size(), size_t(duration * 10));
  ASSERT_EQ(a.size(), b.size());
  // The reference exactly; y within one printed step (0.01 V), u within one PWM count (0.02 V):
  // the receive interrupts may delay the PWM write by a few microseconds, which moves the plant
  // by microvolts and, once in a while, a reading across an ADC code boundary.
  double worst = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].r, b[k].r) << "line " << k;
    worst = std::max({worst, std::fabs(a[k].y - b[k].y), std::fabs(a[k].u - b[k].u)});
    ASSERT_LE(std::fabs(a[k].y - b[k].y), 0.0101) << "line " << k;
    ASSERT_LE(std::fabs(a[k].u - b[k].u), 0.0201) << "line " << k;
  }
  std::printf("[ bench-link ] flood: largest difference from the quiet run %.3f V\n", worst);
  EXPECT_EQ(noisy.telemetry.rejected.size(), 0u);
  // On the grid to the cycle: every sampling period exactly 1,600,000 cycles.
  const auto& c = noisy.outputSampleCycles;
  for (size_t k = 1; k < c.size(); ++k) ASSERT_EQ(c[k] - c[k - 1], 1600000u) << "period " << k;
  const auto stats = hil::periodStats(c, 100000.0);
  std::map<std::string, Fields> lines;
  size_t errors = 0;
  for (const auto& line : noisy.telemetry.replies) {
    auto f = telemetry::replyFields(line.text);
    if (line.t >= 62.5) lines[f["tag"]] = f;
    errors += f["tag"] == "err";
  }
  EXPECT_EQ(lines["cnt"]["drop"], "0");
  EXPECT_EQ(lines["cnt"]["miss"], "0");
  EXPECT_EQ(lines["pi"]["k"], imagePi().first);
  EXPECT_EQ(lines["out"]["mode"], "auto");
  EXPECT_EQ(lines["ref"]["src"], "switch");
  EXPECT_GT(errors, 0u);
  const size_t lineEnds = size_t(std::count(flood.begin(), flood.end(), '\n'));
  std::printf(
      "[ bench-link ] garbage flood: %zu bytes (%zu lines) in %.1f s simulated at 9600 "
      "baud; %zu telemetry lines, all parsed, within 0.01 V (y) and one PWM count (u) of the quiet "
      "run's; %zu #err replies "
      "(counter bad=%s); sampling %zu periods, largest deviation from the 100 ms grid "
      "%.3f us\n",
      flood.size(), lineEnds, double(flood.size()) * 18311 / 16e6, a.size(), errors,
      lines["link"]["bad"].c_str(), stats.periods, stats.maxDeviationUs);
}

// A sender that outruns the replies: 1,200 valid commands back to back at simavr's 9600 baud
// (one byte every 18,311 cycles), every command of the language, none waiting for its answer.
// The board has room for only a few answers a period (its line budget), so most are dropped;
// each must be answered or counted in an "#err busy N" line. Reference: the 1,200 lines sent,
// exactly (the answer to "?" counted by its first line, "#fw"). The receive line loses no byte
// (rx=0), bad= counts the drops and the refusals, and the telemetry goes on on its grid.
TEST_F(BenchLink, AFloodOfCommandsIsEachAnsweredOrCountedAsDropped) {
  const std::vector<std::string> language = {"?",
                                             "k 1.5995 0.95943",
                                             "aw none",
                                             "ref square",
                                             "ctl pi",
                                             "tm checked",
                                             "u 2.50",
                                             "auto",
                                             "clear",
                                             "sf 13 9160",
                                             "tm plain",
                                             "save",
                                             "load",
                                             "defaults",
                                             "ref 2.5",
                                             "ref switch",
                                             "aw conditional"};
  const size_t commands = 1200;
  std::string flood;
  for (size_t i = 0; i < commands; ++i) flood += language[i % language.size()] + "\n";
  const double byteSeconds = 18311 / 16e6;
  const double floodEnd = 1.0 + double(flood.size()) * byteSeconds;
  const double stateAt = floodEnd + 3.0;
  const auto r = run(scenario(stateAt + 1.5, {{1.0, flood}, {stateAt, "?\n"}}));
  const auto c = test::countAnswers(r.telemetry.replies, 0, stateAt);
  const size_t answers = c.answers, dropped = c.dropped, busyLines = c.busyLines,
               refusals = c.refusals;
  std::map<std::string, Fields> state;
  for (const auto& f : repliesAfter(r.telemetry, stateAt)) state[f.at("tag")] = f;
  EXPECT_EQ(answers + dropped, commands)
      << answers << " answered, " << dropped << " counted as dropped in " << busyLines << " lines";
  EXPECT_GT(dropped, 0u) << "the flood outran nothing: not a flood";
  EXPECT_EQ(state["link"]["rx"], "0") << "a byte lost on reception";
  EXPECT_EQ(state["link"]["bad"], std::to_string(dropped + refusals));
  EXPECT_EQ(state["cnt"]["drop"], "0");
  EXPECT_EQ(state["cnt"]["miss"], "0");
  EXPECT_EQ(r.telemetry.rejected.size(), 0u);
  // On the grid to the cycle: every sampling period exactly 1,600,000 cycles.
  const auto& cycles = r.outputSampleCycles;
  for (size_t k = 1; k < cycles.size(); ++k) {
    ASSERT_EQ(cycles[k] - cycles[k - 1], 1600000u) << "period " << k;
  }
  const auto stats = hil::periodStats(cycles, 100000.0);
  std::printf(
      "[ bench-link ] command flood: %zu commands (%zu bytes) in %.2f s simulated at 9600 baud: "
      "%zu answered (%zu of them refusals), %zu dropped and counted in %zu #err busy lines; "
      "answers + drops = %zu; rx=%s bad=%s; sampling %zu periods, largest deviation from the "
      "100 ms grid %.3f us\n",
      commands, flood.size(), floodEnd - 1.0, answers, refusals, dropped, busyLines,
      answers + dropped, state["link"]["rx"].c_str(), state["link"]["bad"].c_str(), stats.periods,
      stats.maxDeviationUs);
}

// ---- through the pty: `lazo hil --pty` and the host commands --------------------------------

using test::shellQuote;
const auto& quote = shellQuote;
using Background = test::BackgroundLazo;
using test::LazoRun;

fs::path scratch(const std::string& name) {
  const fs::path p = fs::path(::testing::TempDir()) /
                     ("lazo_bench_link_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

LazoRun runLazo(const std::string& args, const fs::path& dir) {
  return test::runLazoIn(args, dir);
}

nlohmann::json parseJson(const std::string& text) {
  return nlohmann::json::parse(text, nullptr, false);
}

// A client that opens the pty after another left reads from then on, as from a UNO's port: not
// the lines sent while nobody had it open. Client 1 switches to checked lines and leaves; 0.5 s
// of wall time later (50 samples at 10x pace) client 2 opens. Reference: with the backlog kept,
// its first line would be the one after client 1's last; it must be at least 10 samples later.
TEST_F(BenchLink, APtyClientReadsFromWhenItOpensNotABacklog) {
  const fs::path dir = scratch("pty-backlog");
  const std::string link = (dir / "uno").string();
  // Without the reset that each open causes (it would restart the telemetry plain).
  Background hil("hil --pty --no-reset-on-open --wait-client 60 --pty-link " + quote(link) +
                     " --duration 60 --pace 10 --no-compare --no-plot --json",
                 dir / "hil.err");
  ASSERT_NE(test::waitForLine(dir / "hil.err", "pty: "), "");
  int64_t last = -1, first = -1;
  {
    board::SerialPort port(link, 9600);
    board::BenchLink bench(port, 5);
    bench.waitForBoard();
    bench.command("tm checked");
    bench.collect(5);
    last = bench.samples().back().sequence;
  }
  ::usleep(500000);
  {
    board::SerialPort port(link, 9600);
    board::BenchLink bench(port, 5);
    bench.collect(3);
    // The first line may be cut (the client opened mid-line): the first whole one counts.
    first = bench.samples().front().sequence;
  }
  hil.stop();
  hil.finish();
  EXPECT_GE(last, 5);
  EXPECT_GE(first, last + 10) << "the second client got the lines sent while nobody listened";
}

// The simulated UNO resets when a program opens its port, as a UNO's DTR line does, with its
// bootloader first: settings tuned without `save` survive the next program's open; a power-on
// (a new run on the same --eeprom file) starts from what was saved, and `load` brings back the
// same record.
TEST_F(BenchLink, TunedSettingsSurviveTheNextOpenSavedOnesAPowerCycle) {
  const fs::path dir = scratch("reset-on-open");
  const std::string link = (dir / "uno").string();
  const std::string eeprom = (dir / "eeprom.bin").string();
  const std::string board = "hil --pty --wait-client 60 --pty-link " + quote(link) + " --eeprom " +
                            quote(eeprom) +
                            " --duration 600 --pace 10 --no-compare --no-plot --json";
  {
    Background hil(board, dir / "hil.err");
    ASSERT_NE(test::waitForLine(dir / "hil.err", "pty: "), "");
    LazoRun r = runLazo("tune --port " + quote(link) + " --gain 2.4 --zero 0.9594", dir);
    ASSERT_EQ(r.status, 0) << r.err;
    {
      board::SerialPort port(link, 9600);  // a second program: the board resets
      board::BenchLink bench(port, 5);
      bench.waitForBoard();
      const board::BoardState state = bench.state();
      EXPECT_EQ(state.at("pi", "k"), reportedGain(2.4)) << "lost at the reset of the open";
      EXPECT_EQ(state.at("fw", "reset"), "external");
      EXPECT_EQ(state.at("fw", "start"), "warm");
    }
    r = runLazo("tune --port " + quote(link) + " --gain 2.2 --zero 0.95 --save", dir);
    ASSERT_EQ(r.status, 0) << r.err;
    hil.stop();  // the simulated board's power off: its EEPROM goes into the file
    const LazoRun h = hil.finish();
    const auto j = parseJson(h.out);
    ASSERT_FALSE(j.is_discarded()) << h.out << h.err;
    EXPECT_GE(j["port_opens"].get<int>(), 2) << h.out;
  }
  ASSERT_EQ(fs::file_size(eeprom), 1024u);
  Background hil(board, dir / "hil2.err");
  ASSERT_NE(test::waitForLine(dir / "hil2.err", "pty: "), "");
  board::SerialPort port(link, 9600);
  board::BenchLink bench(port, 5);
  bench.waitForBoard();
  const board::BoardState state = bench.state();
  EXPECT_EQ(state.at("pi", "k"), reportedGain(2.2));
  EXPECT_EQ(state.at("pi", "z"), reportedZero(2.2, 0.95));
  EXPECT_EQ(state.at("fw", "reset"), "power-on");
  EXPECT_EQ(state.at("ee", "status"), "loaded");
  const std::string record = state.at("sf", "rec");
  EXPECT_EQ(bench.command("k 3.0 0.9").rfind("#ok pi k=3.0000", 0), 0u);
  EXPECT_EQ(bench.command("load").rfind("#ok load", 0), 0u);
  const board::BoardState loaded = bench.state();
  EXPECT_EQ(loaded.at("sf", "rec"), record) << "load brought back another record";
  EXPECT_EQ(loaded.at("pi", "k"), reportedGain(2.2));
  hil.stop();
}

TEST_F(BenchLink, PtyCarriesCommandsBothWaysAndWaitsForItsClient) {
  const fs::path dir = scratch("pty");
  const std::string link = (dir / "uno").string();
  Background hil("hil --pty --wait-client 60 --pty-link " + quote(link) +
                     " --duration 12 --pace 10 --no-compare " + "--no-plot --json --csv " +
                     quote((dir / "hil.csv").string()) + " --lines " +
                     quote((dir / "hil.txt").string()),
                 dir / "hil.err");
  // With --json the notice is on stderr, so that stdout is the report alone.
  const std::string first = test::waitForLine(dir / "hil.err", "pty: ");
  EXPECT_NE(first.find("waiting for a client"), std::string::npos) << first;
  ::usleep(300000);  // the simulator must not start before the client
  std::vector<telemetry::Record> got;
  std::string ack, state;
  {
    board::SerialPort port(link, 9600);
    board::BenchLink bench(port, 5);
    bench.collect(10);
    ack = bench.command("k 2.4000 0.95940");
    state = bench.state().at("pi", "k");
    try {
      bench.collect(1000);  // to the end of the run: the pty goes away
    } catch (const std::runtime_error&) {
    }
    got = bench.samples();
  }
  const LazoRun r = hil.finish();
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = parseJson(r.out);
  ASSERT_FALSE(j.is_discarded()) << r.out;
  const std::string expected = "#ok pi k=" + reportedGain(2.4) + " z=" + reportedZero(2.4, 0.9594);
  EXPECT_EQ(ack.rfind(expected, 0), 0u) << ack;
  EXPECT_EQ(state, reportedGain(2.4));
  // Every line the simulator sent, from its first sample on, reached the client in order.
  std::ifstream csv(dir / "hil.csv");
  std::string line;
  std::getline(csv, line);
  size_t k = 0;
  while (std::getline(csv, line)) {
    double t, rr, y, u;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &t, &rr, &y, &u), 4) << line;
    ASSERT_LT(k, got.size()) << "line " << k << " of the run never reached the client";
    EXPECT_DOUBLE_EQ(got[k].r, rr) << k;
    EXPECT_DOUBLE_EQ(got[k].y, y) << k;
    EXPECT_DOUBLE_EQ(got[k].u, u) << k;
    ++k;
  }
  EXPECT_EQ(k, 120u);
  EXPECT_EQ(got.size(), k);
  // The simulator's own account: the acknowledgement left the simulated UART.
  bool acknowledged = false;
  for (const auto& line : j["board_lines"]) {
    acknowledged = acknowledged || line.get<std::string>().rfind(expected, 0) == 0;
  }
  EXPECT_TRUE(acknowledged) << j["board_lines"].dump();
  EXPECT_FALSE(fs::exists(link)) << "the link goes with the run";
}

TEST_F(BenchLink, PtyLinkNeverReplacesAFileAndAClientMayNeverCome) {
  const fs::path dir = scratch("link");
  const fs::path file = dir / "notes.txt";
  std::ofstream(file) << "keep me\n";
  LazoRun r = runLazo("hil --pty --pty-link " + quote(file.string()) + " --duration 1", dir);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("is not a symlink"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  std::ifstream in(file);
  std::string kept;
  std::getline(in, kept);
  EXPECT_EQ(kept, "keep me");
  r = runLazo("hil --pty --wait-client 0.3 --duration 1", dir);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("no client opened the pty"), std::string::npos) << r.err;
  r = runLazo("hil --pty-link " + quote((dir / "x").string()) + " --duration 1", dir);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("need --pty"), std::string::npos) << r.err;
}

TEST_F(BenchLink, StepTestDesignTuneOnTheSimulatedUno) {
  // A ladder other than the seed's: 4.7 k / 220 uF / 10 k / 100 uF.
  plant::RcLadder ladder;
  ladder.r1 = 4700;
  ladder.c1 = 220e-6;
  ladder.r2 = 10000;
  ladder.c2 = 100e-6;
  const Eigen::Vector3d den = ladder.denominator();
  const double disc = std::sqrt(den(1) * den(1) - 4 * den(0) * den(2));
  const double truth[2] = {(-den(1) + disc) / (2 * den(0)), (-den(1) - disc) / (2 * den(0))};
  const fs::path dir = scratch("loop");
  const std::string link = (dir / "uno").string();
  Background hil("hil --pty --wait-client 60 --pty-link " + quote(link) +
                     " --duration 900 --pace 20 " +
                     "--no-compare --no-plot --r1 4700 --c1 220e-6 --r2 10000 --c2 100e-6 " +
                     "--csv " + quote((dir / "hil.csv").string()),
                 dir / "hil.err");
  hil.readLine();
  // From rest: 25 s at u = 0 V first (the slow mode decays to 4e-6 of its start), so that the
  // state the step starts from does not depend on when the host got to it.
  {
    board::SerialPort port(link, 9600);
    board::BenchLink bench(port, 10);
    bench.waitForBoard();
    bench.command("u 0.00");
    bench.collect(250);
  }
  const fs::path model = dir / "step.json";
  LazoRun r = runLazo("step-test --port " + quote(link) +
                          " --from 0 --to 4.8 --settle 3 --record 40 --timeout 10 " + "--output " +
                          quote(model.string()) + " --csv " + quote((dir / "step.csv").string()) +
                          " --plot " + quote((dir / "step.png").string()) + " --json",
                      dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto st = parseJson(r.out);
  ASSERT_FALSE(st.is_discarded()) << r.out;
  EXPECT_EQ(st["restored"]["sent"], "u 0.00") << "the mode it found";
  const auto poles = st["model"]["poles"];
  const double slow = poles[0], fast = poles[1];
  EXPECT_NEAR(slow / truth[0], 1.0, 0.05) << "slow pole " << slow << " vs " << truth[0];
  EXPECT_NEAR(fast / truth[1], 1.0, 0.05) << "fast pole " << fast << " vs " << truth[1];
  EXPECT_TRUE(fs::exists(dir / "step.csv"));
  EXPECT_TRUE(fs::exists(dir / "step.png"));
  std::printf(
      "[ bench-link ] step-test: poles %.4f, %.4f 1/s (ladder %.4f, %.4f: %+.2f %%, "
      "%+.2f %%), K %.4f\n",
      slow, fast, truth[0], truth[1], 100 * (slow / truth[0] - 1), 100 * (fast / truth[1] - 1),
      double(st["model"]["K"]));

  const fs::path design = dir / "design.json";
  r = runLazo("design --plant " + quote(model.string()) + " --json", dir);
  ASSERT_EQ(r.status, 0) << r.err;
  std::ofstream(design) << r.out;
  const auto d = parseJson(r.out);
  ASSERT_TRUE(d.contains("record")) << r.out.substr(0, 2000);
  // The design's prediction of the square wave's rising edge (1 -> 3.5 V), for its record (the
  // PI searched on the square wave when the model is a ladder).
  double predicted = -1;
  const auto& experiment =
      d.contains("experiment_record") ? d["experiment_record"] : d["experiment"];
  for (const auto& e : experiment["edges"]) {
    if (!e.value("start", false) && e.value("from", 0.0) < e.value("to", 0.0) &&
        e["settling_time"].is_number()) {
      predicted = e["settling_time"];
      break;
    }
  }
  ASSERT_GT(predicted, 0) << experiment.dump();

  r = runLazo("tune --port " + quote(link) + " --timeout 10 --settings " + quote(design.string()) +
                  " --json",
              dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto tuned = parseJson(r.out);
  EXPECT_TRUE(tuned["checked"].get<bool>());

  // The tuned board back in closed loop for 40 s, sample by sample.
  std::vector<telemetry::Record> samples;
  {
    board::SerialPort port(link, 9600);
    board::BenchLink bench(port, 5);
    bench.waitForBoard();  // the open reset the board: its bootloader first
    bench.command("auto");
    const size_t from = bench.samples().size();
    bench.collect(400);
    samples.assign(bench.samples().begin() + long(from), bench.samples().end());
  }
  hil.stop();
  hil.finish();
  double measured = -1;
  for (const auto& e : sim::findEdges(samples)) {
    // A period after `auto` (the loop starts from the manual output): the tuned steady state.
    if (!e.isStart && e.to > e.from && e.metrics.settlingTime && samples.front().t + 12 < e.t) {
      measured = *e.metrics.settlingTime;
      break;
    }
  }
  ASSERT_GT(measured, 0) << "no settled rising edge from 12 to 40 s after tuning";
  EXPECT_NEAR(measured, predicted, 0.3);
  std::printf(
      "[ bench-link ] tuned from the step test's design: rising edge settles in %.2f s on "
      "the simulated UNO, the design predicts %.2f s\n",
      measured, predicted);
}

TEST_F(BenchLink, MonitorRecordsEverythingWhileCommandsAreSent) {
  const fs::path dir = scratch("monitor");
  const std::string link = (dir / "uno").string();
  std::ofstream(dir / "commands.txt") << "k 2.4000 0.95940\nbogus\n?\n";
  Background hil("hil --pty --wait-client 60 --pty-link " + quote(link) +
                     " --duration 10 --pace 10 --no-compare " + "--no-plot --json --csv " +
                     quote((dir / "hil.csv").string()) + " --lines " +
                     quote((dir / "hil.txt").string()),
                 dir / "hil.err");
  EXPECT_NE(test::waitForLine(dir / "hil.err", "pty: "), "");
  const LazoRun m = runLazo("monitor --port " + quote(link) + " --commands --json --no-status " +
                                "--duration 60 --csv " + quote((dir / "monitor.csv").string()) +
                                " < " + quote((dir / "commands.txt").string()),
                            dir);
  const LazoRun h = hil.finish();
  ASSERT_EQ(h.status, 0) << h.err;
  ASSERT_EQ(m.status, 0) << m.err;
  const auto j = parseJson(m.out);
  ASSERT_FALSE(j.is_discarded()) << m.out;
  EXPECT_EQ(j["lines"], 100) << "every telemetry line of the 10-s run";
  EXPECT_EQ(j["lines_malformed"], 0);
  EXPECT_EQ(j["commands_sent"], 3 + 2);  // and the monitor's own "tm checked" and "?"
  EXPECT_EQ(j["lines_dropped"], 0) << "measured from the checked lines' sample numbers";
  EXPECT_GE(j["replies"].get<int>(), 2 + 7);  // boot state, #ok, #err, the state asked for
  std::ifstream in(dir / "monitor.rejected.txt");
  const std::string log((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(log.find("# sent "), std::string::npos) << log;
  EXPECT_NE(log.find("#ok pi k=" + reportedGain(2.4) + " z=" + reportedZero(2.4, 0.9594)),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("#err unknown"), std::string::npos) << log;
  // The CSV holds the telemetry only, the same values as the simulator's own record.
  std::ifstream a(dir / "monitor.csv"), b(dir / "hil.csv");
  std::string la, lb;
  while (std::getline(a, la) && la.rfind("#", 0) == 0) {
  }  // the controller the board ran, then the header
  std::getline(b, lb);
  size_t n = 0;
  while (std::getline(b, lb)) {
    ASSERT_TRUE(std::getline(a, la)) << "monitor lost line " << n;
    double ta, ra, ya, ua, tb, rb, yb, ub;
    ASSERT_EQ(std::sscanf(la.c_str(), "%lf,%lf,%lf,%lf", &ta, &ra, &ya, &ua), 4) << la;
    ASSERT_EQ(std::sscanf(lb.c_str(), "%lf,%lf,%lf,%lf", &tb, &rb, &yb, &ub), 4) << lb;
    EXPECT_TRUE(ra == rb && ya == yb && ua == ub) << n << ": " << la << " vs " << lb;
    ++n;
  }
  EXPECT_EQ(n, 100u);
}

}  // namespace
