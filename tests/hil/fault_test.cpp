// Faults on the production .hex in simavr: sensor faults on A2 (open, short, stuck), hangs
// (Timer1's or the ADC's interrupt switched off from outside), resets, and garbage on the line.
// Every time is simulated time. These tests fail, never skip, when the firmware is missing.
#include <gtest/gtest.h>
#include <algorithm>

#include <cmath>
#include <fstream>
#include <map>

#include "firmware/core/crc16.hpp"
#include "host/hil/hil_timing.hpp"
#include "host/hil/simavr_board.hpp"
#include "host/sim/host_run.hpp"

namespace {

using namespace lazo;
using Kind = sim::SensorFault::Kind;
using Line = telemetry::LineAssembler::Line;

class HilFault : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string hex = hil::defaultFirmwarePath();
    ASSERT_TRUE(std::ifstream(hex).good())
        << "the firmware " << hex << " is missing: the HIL tests need the AVR build";
  }
};

core::Settings withController(core::ControllerKind kind) {
  core::Settings s = core::defaultSettings();
  s.controller.kind = kind;
  return s;
}

std::vector<Line> repliesTagged(const telemetry::Telemetry& t, const std::string& tag) {
  std::vector<Line> out;
  for (const auto& line : t.replies) {
    const auto f = telemetry::replyFields(line.text);
    if (f.at("tag") == tag && !f.count("ok")) out.push_back(line);
  }
  return out;
}

std::vector<Line> faultLines(const telemetry::Telemetry& t) {
  std::vector<Line> out;
  for (const auto& line : repliesTagged(t, "fault")) {
    if (telemetry::replyFields(line.text).at("f") != "none") out.push_back(line);
  }
  return out;
}

// The last telemetry record before t and the first after it.
const telemetry::Record& lastBefore(const telemetry::Telemetry& t, double time) {
  const telemetry::Record* r = &t.records.front();
  for (const auto& x : t.records) {
    if (x.t < time) r = &x;
  }
  return *r;
}
const telemetry::Record& firstAfter(const telemetry::Telemetry& t, double time) {
  for (const auto& x : t.records) {
    if (x.t > time) return x;
  }
  return t.records.back();
}

TEST_F(HilFault, EachSensorFaultIsDetectedWithinOneSecondLatchedWithUAtZero) {
  struct Case {
    Kind kind;
    double t;
    const char* name;
  };
  // Steady state (1 V) and the rise after 12 s; a sensor stuck at rest shows at the next edge
  // (12 s), when the loop moves u.
  for (const auto controller : {core::ControllerKind::kPi, core::ControllerKind::kStateFeedback}) {
    for (const Case c : {Case{Kind::kOpen, 10.05, "open"}, Case{Kind::kOpen, 12.55, "open"},
                         Case{Kind::kShort, 10.05, "short"}, Case{Kind::kShort, 12.55, "short"},
                         Case{Kind::kStuck, 12.55, "stuck"}, Case{Kind::kStuck, 10.05, "stuck"}}) {
      SCOPED_TRACE(std::string(c.name) + " at " + std::to_string(c.t) + " s, controller " +
                   std::to_string(int(controller)));
      sim::Scenario s;
      s.duration = 20;
      s.saved = withController(controller);
      s.sensorFaults = {{c.kind, c.t, 0}};
      const auto r = hil::runHil(hil::hilConfigFor(s));
      const auto faults = faultLines(r.telemetry);
      ASSERT_EQ(faults.size(), 1u);
      const double observable = c.kind == Kind::kStuck && c.t < 12 ? 12.0 : c.t;
      const double delay = faults[0].t - observable;
      EXPECT_GT(faults[0].t, c.t);
      EXPECT_LT(delay, 1.0);
      RecordProperty(std::string(c.name) + "_" + std::to_string(int(c.t * 100)) + "_ctl" +
                         std::to_string(int(controller)) + "_ms",
                     int(std::lround(delay * 1000)));
      // Latched: u = 0 on every line after it, to the end, and the state says so.
      int after = 0;
      for (const auto& rec : r.telemetry.records) {
        if (rec.t <= faults[0].t) continue;
        ASSERT_EQ(rec.u, 0.0) << rec.t;
        ++after;
      }
      EXPECT_GT(after, 50);
      // The host-native run of the same scenario finds it at the same sample.
      const auto host = sim::runHostNative(s);
      const auto hostFaults = faultLines(host.telemetry);
      ASSERT_EQ(hostFaults.size(), 1u);
      EXPECT_EQ(telemetry::replyFields(hostFaults[0].text), telemetry::replyFields(faults[0].text));
    }
  }
}

TEST_F(HilFault, ClearUnlatchesAndTheLoopRestartsFromZero) {
  sim::Scenario s;
  s.duration = 24;
  s.sensorFaults = {{Kind::kShort, 12.55, 2.0}};  // the sensor recovers at 14.55 s
  s.sends = {{15.02, "clear\n"}};
  const auto r = hil::runHil(hil::hilConfigFor(s));
  ASSERT_EQ(faultLines(r.telemetry).size(), 1u);
  // Latched while the sensor reads right again (14.55 .. 15.0 s).
  EXPECT_EQ(lastBefore(r.telemetry, 15.0).u, 0.0);
  bool acknowledged = false;
  for (const auto& line : r.telemetry.replies) {
    acknowledged |= line.text.rfind("#ok fault f=none", 0) == 0;
  }
  EXPECT_TRUE(acknowledged);
  // From u = 0, not from a wound-up integrator: the bumpless restart adds only the integral
  // action of the error, K (1 - z0) e = 1.6 x 0.04 x 2.5 V = 0.16 V, then the loop closes in.
  const auto& first = firstAfter(r.telemetry, 15.12);
  EXPECT_GT(first.u, 0.0);
  EXPECT_LT(first.u, 0.3);
  EXPECT_GT(lastBefore(r.telemetry, 18.0).u, 1.0);
}

TEST_F(HilFault, NoFalseAlarmOverTheNormalScenarios) {
  int runs = 0;
  plant::RcLadder nominal;
  for (const auto controller : {core::ControllerKind::kPi, core::ControllerKind::kStateFeedback}) {
    // The 16 corners of +-20 % parts with 2 LSB of noise, and the nominal plant without noise.
    for (int m = 0; m < 17; ++m) {
      sim::Scenario s;
      s.saved = withController(controller);
      if (m < 16) {
        s.plant.r1 = nominal.r1 * ((m & 1) ? 1.2 : 0.8);
        s.plant.r2 = nominal.r2 * ((m & 2) ? 1.2 : 0.8);
        s.plant.c1 = nominal.c1 * ((m & 4) ? 1.2 : 0.8);
        s.plant.c2 = nominal.c2 * ((m & 8) ? 1.2 : 0.8);
        s.adcNoiseLsb = 2;
      }
      const auto r = hil::runHil(hil::hilConfigFor(s));
      ASSERT_EQ(r.telemetry.records.size(), 480u);
      EXPECT_TRUE(faultLines(r.telemetry).empty()) << "corner " << m;
      ++runs;
    }
    // A potentiometer swept and jumped across its range (switch HIGH), with noise.
    sim::Scenario pot;
    pot.saved = withController(controller);
    pot.switchHigh = sim::Profile{{{0.0, 1.0}}};
    pot.potentiometer =
        sim::Profile::parse("0:5,2:0,2.5:5,3:0,8:5,14:2.5,20:0,25:1,30:2,35:3,40:4", "--pot", 0, 5);
    pot.adcNoiseLsb = 2;
    EXPECT_TRUE(faultLines(hil::runHil(hil::hilConfigFor(pot)).telemetry).empty());
    ++runs;
    // Manual step tests and back to auto, with noise.
    sim::Scenario manual;
    manual.saved = withController(controller);
    manual.duration = 60;
    manual.adcNoiseLsb = 2;
    manual.sends = {{1, "u 5\n"},   {6, "u 0\n"},  {14, "u 1\n"}, {20, "u 4\n"},
                    {26, "auto\n"}, {32, "u 5\n"}, {52, "u 3\n"}};
    EXPECT_TRUE(faultLines(hil::runHil(hil::hilConfigFor(manual)).telemetry).empty());
    ++runs;
  }
  RecordProperty("runs", runs);
}

TEST_F(HilFault, HangIsRecoveredByTheWatchdogWithinOneSecondBumplessly) {
  for (const auto controller : {core::ControllerKind::kPi, core::ControllerKind::kStateFeedback}) {
    for (const char* what : {"timer", "adc"}) {
      SCOPED_TRACE(std::string(what) + ", controller " + std::to_string(int(controller)));
      sim::Scenario s;
      s.duration = 20;
      s.saved = withController(controller);
      hil::HilConfig config = hil::hilConfigFor(s);
      const double hangAt = 10.03;
      config.events.push_back({hil::Event::Kind::kHang, hangAt, what});
      const auto r = hil::runHil(config);
      EXPECT_EQ(r.hangs, 1u);
      const auto boots = repliesTagged(r.telemetry, "boot");
      ASSERT_EQ(boots.size(), 2u);
      const auto boot = telemetry::replyFields(boots[1].text);
      EXPECT_EQ(boot.at("reset"), "watchdog");
      EXPECT_EQ(boot.at("start"), "warm");
      // Recovered: the first telemetry line after the watchdog's boot line, within 1 s of the hang.
      const auto& before = lastBefore(r.telemetry, hangAt);
      const auto& back = firstAfter(r.telemetry, boots[1].t);
      const double recovery = back.t - hangAt;
      EXPECT_LT(recovery, 1.0);
      EXPECT_GT(recovery, 0.5);  // the watchdog's 500 ms, at least
      RecordProperty(
          std::string("recovery_") + what + "_ctl" + std::to_string(int(controller)) + "_ms",
          int(std::lround(recovery * 1000)));
      // Bumpless: the PWM pin held its level through the hang, and the loop goes on from the last
      // output (the PI; a cold one would start from K e, near 0 V here) or from the measured
      // output at rest (the state feedback): two PWM counts (0.039 V) and the 10 mV print step.
      EXPECT_NEAR(back.u, before.u, 0.05);
      EXPECT_GT(back.u, 0.5);
      EXPECT_EQ(hil::boardEvents(r.telemetry).boots, 2u);
      EXPECT_GE(hil::boardEvents(r.telemetry).linesMissing, 5u);  // ~0.6 s without a line
      EXPECT_TRUE(faultLines(r.telemetry).empty());
    }
  }
}

TEST_F(HilFault, ResetMidRunKeepsTheSettingsAndTheModeAndIsBumpless) {
  // Tuned and saved: K = 2.4 and checked telemetry; then manual mode from 5 s. The reset pin
  // (a port's DTR) keeps the live settings; the run has no bootloader.
  core::Settings saved = core::defaultSettings();
  core::piFromCommand(24000, 95940, saved.controller.piG0Q15, saved.controller.piG1Q15);
  saved.telemetry = core::TelemetryFormat::kChecked;
  for (const bool manual : {false, true}) {
    SCOPED_TRACE(manual ? "manual" : "auto");
    sim::Scenario s;
    s.duration = 16;
    s.saved = saved;
    if (manual) s.sends = {{5.0, "u 2\n"}};
    s.resets = {10.013};  // in the middle of a telemetry line
    const auto r = hil::runHil(hil::hilConfigFor(s));
    const auto boots = repliesTagged(r.telemetry, "boot");
    ASSERT_EQ(boots.size(), 2u);
    const auto boot = telemetry::replyFields(boots[1].text);
    EXPECT_EQ(boot.at("reset"), "external");
    EXPECT_EQ(boot.at("start"), "warm");
    // The record it runs: the saved one (its CRC on the "#sf" line of the boot's state, computed
    // here from the bytes).
    const auto records = repliesTagged(r.telemetry, "sf");
    const auto bootRecord = std::find_if(records.begin(), records.end(),
                                         [&](const Line& line) { return line.t > boots[1].t; });
    ASSERT_NE(bootRecord, records.end()) << "no #sf line after the reset";
    EXPECT_EQ(telemetry::replyFields(bootRecord->text).at("rec"),
              std::to_string(core::crc16(&saved.controller, sizeof saved.controller)));
    const auto& before = lastBefore(r.telemetry, 10.013);
    const auto& back = firstAfter(r.telemetry, boots[1].t);
    // Plain lines after a warm start (the Serial Plotter's format); the EEPROM's checked format
    // only at a power-on.
    EXPECT_LT(back.sequence, 0);
    EXPECT_NEAR(back.u, before.u, 0.04);
    if (manual) {
      EXPECT_NEAR(back.u, 2.0, 0.02);
      EXPECT_NEAR(lastBefore(r.telemetry, 16).u, 2.0, 0.02);
    }
    bool gainKept = false;
    for (const auto& line : repliesTagged(r.telemetry, "pi")) {
      gainKept |= line.t > boots[1].t && line.text.find("k=2.4000") != std::string::npos;
    }
    EXPECT_TRUE(gainKept);
    const auto outs = repliesTagged(r.telemetry, "out");
    ASSERT_FALSE(outs.empty());
    EXPECT_NE(outs.back().text.find(manual ? "mode=manual" : "mode=auto"), std::string::npos);
  }
}

TEST_F(HilFault, CheckedTelemetryNeverAcceptsAGarbledLineWithAWrongValue) {
  core::Settings saved = core::defaultSettings();
  saved.telemetry = core::TelemetryFormat::kChecked;
  sim::Scenario s;
  s.duration = 30;
  s.saved = saved;
  const hil::HilConfig clean = hil::hilConfigFor(s);
  const auto reference = hil::runHil(clean);
  std::map<int, telemetry::Record> bySequence;
  for (const auto& rec : reference.telemetry.records) bySequence[rec.sequence] = rec;
  ASSERT_EQ(bySequence.size(), 300u);

  // Bursts into the stream every 0.1 s, at 5 ms steps through the line: digits, newlines,
  // tabs, field names, whole fake lines, binary.
  hil::HilConfig noisy = clean;
  const char* bursts[] = {
      "7", "\n",   "1\n",      "\t", "u:4", "r:1.00\ty:0.98\tu:1.23\tn:7\tc:0000\n",
      ".", "\r\n", "\x80\xff", "c:", "99",  "\n\n3"};
  int injected = 0;
  for (int k = 0; k < 280; ++k) {
    const double t = 0.5 + k * 0.1 + (k % 10) * 0.01;  // half of them while a line is sent
    noisy.events.push_back({hil::Event::Kind::kInjectBytes, t, bursts[k % 12]});
    ++injected;
  }
  const auto r = hil::runHil(noisy);
  int accepted = 0;
  for (const auto& rec : r.telemetry.records) {
    ASSERT_GE(rec.sequence, 0) << "a plain line was accepted at " << rec.t;
    const auto it = bySequence.find(rec.sequence);
    ASSERT_NE(it, bySequence.end()) << rec.sequence;
    EXPECT_EQ(rec.r, it->second.r) << rec.sequence;
    EXPECT_EQ(rec.y, it->second.y) << rec.sequence;
    EXPECT_EQ(rec.u, it->second.u) << rec.sequence;
    ++accepted;
  }
  // The lines the bursts missed survive.
  EXPECT_GT(accepted, 50);
  EXPECT_GT(r.telemetry.rejected.size(), 0u);
  RecordProperty("bursts", injected);
  RecordProperty("accepted", accepted);
  RecordProperty("rejected", int(r.telemetry.rejected.size()));
}

}  // namespace
