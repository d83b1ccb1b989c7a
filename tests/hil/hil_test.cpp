// Hardware in the loop: the production .hex in simavr against the simulated RC plant. Every
// figure comes from simulated cycles. These tests fail, never skip, when the firmware is missing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "firmware/core/board.hpp"
#include "hal/host/uno_converters.hpp"
#include "host/hil/hil_timing.hpp"
#include "host/hil/simavr_board.hpp"
#include "host/sim/edge_report.hpp"
#include "host/sim/host_run.hpp"

namespace {

using namespace lazo;

class Hil : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string hex = hil::defaultFirmwarePath();
    ASSERT_TRUE(std::ifstream(hex).good())
        << "the firmware " << hex << " is missing: the HIL tests need the AVR build "
        << "(cmake --build build builds it; gcc-avr and avr-libc must be installed)";
  }
  static hil::HilResult run(const sim::Scenario& s) { return hil::runHil(hil::hilConfigFor(s)); }
};

std::vector<sim::Edge> laterEdges(const std::vector<telemetry::Record>& records) {
  std::vector<sim::Edge> edges;
  for (const auto& e : sim::findEdges(records)) {
    if (!e.isStart) edges.push_back(e);
  }
  return edges;
}

TEST_F(Hil, SeedScenarioMatchesHostNativeAndTheSeed) {
  const sim::Scenario s;
  const auto hil = run(s);
  const auto host = sim::runHostNative(s);
  ASSERT_EQ(hil.telemetry.records.size(), 480u);
  EXPECT_EQ(hil.telemetry.rejected.size(), 0u);
  const auto edges = laterEdges(hil.telemetry.records);
  const auto hostEdges = laterEdges(host.telemetry.records);
  ASSERT_EQ(edges.size(), 7u);
  ASSERT_EQ(hostEdges.size(), 7u);
  for (size_t k = 0; k < edges.size(); ++k) {
    const auto& m = edges[k].metrics;
    const auto& h = hostEdges[k].metrics;
    // Against the host-native run: one ADC count and the 10 mV print step; one sample.
    EXPECT_NEAR(m.finalValue, h.finalValue, 0.0101) << edges[k].t;
    // Overshoot in % of the 2.5 V step: 10 mV is 0.4 %.
    EXPECT_NEAR(m.overshootPercent, h.overshootPercent, 0.41) << edges[k].t;
    EXPECT_EQ(bool(m.settlingTime), bool(h.settlingTime)) << edges[k].t;
    if (m.settlingTime && h.settlingTime) {
      EXPECT_NEAR(*m.settlingTime, *h.settlingTime, 0.101);
    }
    if (edges[k].to > edges[k].from) {
      // Seed Fig. 11: 3.4992 V, ~4.1 s (checked 3.4987 V, 4.09 s).
      EXPECT_NEAR(m.finalValue, 3.4992, 0.02);
      ASSERT_TRUE(m.settlingTime);
      EXPECT_NEAR(*m.settlingTime, 4.1, 0.2);
    } else if (edges[k].t > 12) {
      // Seed Fig. 11: 6.18 % of the 1 V target below it (checked 6.13 %), not within 2 % in 6 s.
      // In % of the 2.5 V step: 6.13 % x 1 V / 2.5 V = 2.452 %, within 10 mV (0.4 %).
      EXPECT_NEAR(m.overshootPercent, 6.13 * 1.0 / 2.5, 0.4);
      EXPECT_FALSE(m.settlingTime);
    }
  }
}

TEST_F(Hil, SameTelemetryAsHostNativeLineByLine) {
  const sim::Scenario s;
  const auto hil = run(s);
  const auto host = sim::runHostNative(s);
  const auto& a = hil.telemetry.records;
  const auto& b = host.telemetry.records;
  ASSERT_EQ(a.size(), b.size());
  double worstY = 0, worstU = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_DOUBLE_EQ(a[k].r, b[k].r) << k;
    // One ADC count (4.9 mV) shows as at most one 10 mV step of the two-decimal print; one PWM
    // count (19.6 mV) as at most two.
    EXPECT_LE(std::fabs(a[k].y - b[k].y), 0.0101) << "line " << k;
    EXPECT_LE(std::fabs(a[k].u - b[k].u), 0.0201) << "line " << k;
    worstY = std::max(worstY, std::fabs(a[k].y - b[k].y));
    worstU = std::max(worstU, std::fabs(a[k].u - b[k].u));
  }
  RecordProperty("worst_y_difference_mV", int(std::lround(worstY * 1000)));
  RecordProperty("worst_u_difference_mV", int(std::lround(worstU * 1000)));
}

TEST_F(Hil, DisturbancesMatchHostNativeLineByLine) {
  // A load, an input offset and a part change, each between sampling instants, applied by the
  // one plant both boards integrate: the telemetry agrees as without them (one ADC count, one
  // PWM count), and the disturbances did move the loop.
  using Kind = plant::Disturbance::Kind;
  sim::Scenario s;
  s.disturbances.events = {{Kind::kLoad, 8.05, 470e3},
                           {Kind::kInputOffset, 20.033, 0.3},
                           {Kind::kPart, 30.071, 47e-6, plant::LadderPart::kC2}};
  const auto hil = run(s);
  const auto host = sim::runHostNative(s);
  const auto plain = sim::runHostNative(sim::Scenario());
  const auto& a = hil.telemetry.records;
  const auto& b = host.telemetry.records;
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(b.size(), plain.telemetry.records.size());
  double moved = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_DOUBLE_EQ(a[k].r, b[k].r) << k;
    EXPECT_LE(std::fabs(a[k].y - b[k].y), 0.0101) << "line " << k;
    EXPECT_LE(std::fabs(a[k].u - b[k].u), 0.0201) << "line " << k;
    moved = std::max(moved, std::fabs(b[k].u - plain.telemetry.records[k].u));
  }
  EXPECT_GT(moved, 0.25);  // the offset alone moves u by 0.3 V at rest
}

TEST_F(Hil, SamplingInstantsLieOnTheHundredMillisecondGrid) {
  sim::Scenario s;
  s.duration = 100.1;  // 1001 samples, 1000 periods
  const auto r = run(s);
  ASSERT_GE(r.outputSampleCycles.size(), 1001u);
  const auto stats = hil::periodStats(r.outputSampleCycles, 100000.0);
  EXPECT_GE(stats.periods, 1000u);
  // Brief's target: at most 1 us of jitter (the seed's firmware: up to 2,050 us).
  EXPECT_LE(stats.maxUs - 100000.0, 1.0);
  EXPECT_LE(100000.0 - stats.minUs, 1.0);
  EXPECT_LE(stats.maxDeviationUs, 1.0);
  RecordProperty("max_grid_deviation_ns", int(std::lround(stats.maxDeviationUs * 1000)));
  // A1 follows the burst of A2 conversions (13 ADC clocks of 128 cycles each; the very first
  // one takes 25), each plus the ADC interrupt's entry, the same every time.
  const uint64_t lag = r.potSampleCycles[1] - r.outputSampleCycles[1];
  EXPECT_GE(lag, lazo::board::kOutputConversions * 13u * 128u);
  EXPECT_LE(lag, lazo::board::kOutputConversions * (13u * 128u + 64u));
  for (size_t k = 1; k < r.outputSampleCycles.size(); ++k) {
    ASSERT_EQ(r.potSampleCycles[k] - r.outputSampleCycles[k], lag) << k;
  }
}

TEST_F(Hil, OneTelemetryLineEveryHundredMilliseconds) {
  sim::Scenario s;
  s.duration = 100.1;
  const auto r = run(s);
  ASSERT_EQ(r.telemetry.records.size(), 1001u);
  std::vector<double> t;
  for (const auto& rec : r.telemetry.records) t.push_back(rec.t);
  const auto stats = hil::periodStatsSeconds(t, 100000.0);
  // Lines of equal length leave the UART 100 ms apart, to the bit time (104 us).
  EXPECT_NEAR(stats.minUs, 100000.0, 104.0);
  EXPECT_NEAR(stats.maxUs, 100000.0, 104.0);
}

TEST_F(Hil, SquareWaveTogglesEverySixSeconds) {
  sim::Scenario s;
  s.duration = 48;
  const auto r = run(s);
  const auto& rec = r.telemetry.records;
  ASSERT_EQ(rec.size(), 480u);
  EXPECT_DOUBLE_EQ(rec[0].r, 3.5);  // 3.5 V first, as the seed intends
  std::vector<size_t> toggles;
  for (size_t k = 1; k < rec.size(); ++k) {
    if (rec[k].r != rec[k - 1].r) toggles.push_back(k);
  }
  ASSERT_EQ(toggles.size(), 7u);
  for (size_t i = 0; i < toggles.size(); ++i) {
    EXPECT_EQ(toggles[i], 60 * (i + 1));
    // The sample that first used the new level, in simulated time from tick 0: 6.000 s apart.
    const double t = double(r.outputSampleCycles[toggles[i]] - r.tick0Cycle) / hil::kCpuHz;
    EXPECT_NEAR(t, 6.0 * double(i + 1), 1e-6);
  }
}

TEST_F(Hil, SwitchChangeIsPickedUpWithinHalfASecond) {
  sim::Scenario s;
  s.duration = 6;
  s.switchHigh = sim::Profile{{{0.0, 0.0}, {2.33, 1.0}, {4.07, 0.0}}};
  s.potentiometer = sim::Profile{{{0.0, 2.0}}};  // 2.0 V -> 409 counts -> r = 1.9995 V
  const auto r = run(s);
  const auto& rec = r.telemetry.records;
  ASSERT_EQ(rec.size(), 60u);
  size_t firstPot = 0, backToSquare = 0;
  for (size_t k = 0; k < rec.size(); ++k) {
    if (!firstPot && std::fabs(rec[k].r - 2.0) < 0.01) firstPot = k;
    if (firstPot && !backToSquare && rec[k].r == 3.5) backToSquare = k;
  }
  EXPECT_EQ(firstPot, 25u);      // first 500-ms poll after 2.33 s
  EXPECT_EQ(backToSquare, 45u);  // first poll after 4.07 s
  EXPECT_LE(firstPot * 0.1 - 2.33, 0.5);
  EXPECT_LE(backToSquare * 0.1 - 4.07, 0.5);
}

TEST_F(Hil, PotentiometerModeTracksTheMappedReference) {
  sim::Scenario s;
  s.duration = 30;
  s.switchHigh = sim::Profile{{{0.0, 1.0}}};
  s.potentiometer = sim::Profile{{{0.0, 1.0}, {10.0, 4.0}, {20.0, 2.5}}};
  const auto r = run(s);
  const auto& rec = r.telemetry.records;
  ASSERT_EQ(rec.size(), 300u);
  for (size_t k = 0; k < rec.size(); ++k) {
    const double pot = s.potentiometer.at(k * 0.1);
    // The seed's map(): 0..1023 counts -> 1..3.5 V, of the UNO's code floor(V 1024 / 5).
    const double expected = 1.0 + 2.5 * hal::host::adcCode(pot) / 1023.0;
    EXPECT_NEAR(rec[k].r, expected, 0.0051) << k;
  }
  for (double tEnd : {9.9, 19.9, 29.9}) {
    const auto& last = rec[size_t(std::lround(tEnd * 10))];
    EXPECT_NEAR(last.y, last.r, 0.02 * last.r) << tEnd;  // within the 2 % band after 10 s
  }
}

TEST_F(Hil, SaturatedCommandsAreConstantPinLevels) {
  const auto r = run(sim::Scenario());
  const auto& rec = r.telemetry.records;
  size_t high = 0, low = 0;
  // Line k reports the u written at sample k; pinPeriods[k] covers sample k to k + 1, and the
  // new duty takes effect within one PWM period (1.024 ms) of the write: skip the first 2 ms.
  for (size_t k = 0; k + 1 < rec.size(); ++k) {
    const auto& p = r.pinPeriods[k];
    const uint64_t cycles = r.outputSampleCycles[k + 1] - r.outputSampleCycles[k];
    if (rec[k].u == 5.0 && k > 0 && rec[k - 1].u == 5.0) {
      EXPECT_EQ(p.edges, 0u) << k;
      EXPECT_EQ(p.highCycles, cycles) << k;
      ++high;
    } else if (rec[k].u == 0.0 && k > 0 && rec[k - 1].u == 0.0) {
      EXPECT_EQ(p.edges, 0u) << k;
      EXPECT_EQ(p.highCycles, 0u) << k;
      ++low;
    } else if (rec[k].u > 0.1 && rec[k].u < 4.9 && k > 0 && rec[k - 1].u == rec[k].u) {
      // PWM in between: the duty of the pin is (counts + 1) / 256 of the time.
      const double duty = double(p.highCycles) / double(cycles);
      EXPECT_NEAR(duty, (std::lround(rec[k].u * 51) + 1) / 256.0, 0.01) << k;
    }
  }
  EXPECT_GT(high, 10u);
  EXPECT_GT(low, 10u);
}

TEST_F(Hil, OtherComponentValuesRunAndReportMetrics) {
  sim::Scenario s;
  s.plant.r1 *= 1.2;
  s.plant.r2 *= 1.2;
  s.plant.c1 *= 1.2;
  s.plant.c2 *= 1.2;
  const auto r = run(s);
  const auto host = sim::runHostNative(s);
  ASSERT_EQ(r.telemetry.records.size(), 480u);
  const auto edges = laterEdges(r.telemetry.records);
  const auto hostEdges = laterEdges(host.telemetry.records);
  ASSERT_EQ(edges.size(), 7u);
  ASSERT_EQ(hostEdges.size(), 7u);
  for (size_t k = 0; k < edges.size(); ++k) {
    EXPECT_NEAR(edges[k].metrics.finalValue, hostEdges[k].metrics.finalValue, 0.0101);
    EXPECT_TRUE(std::isfinite(edges[k].metrics.overshootPercent));
  }
  // A slower plant: the high edge settles later than the nominal one (4.1 s), if at all.
  for (const auto& e : edges) {
    if (e.to > e.from && e.metrics.settlingTime) {
      EXPECT_GT(*e.metrics.settlingTime, 4.1);
    }
  }
}

TEST_F(Hil, AntiWindupSettingsBehaveAsTheirHostNativeRuns) {
  // The one image, with each policy saved in its EEPROM, as the bench link would leave it.
  for (auto mode : {core::AntiWindup::kClampState, core::AntiWindup::kConditional}) {
    sim::Scenario s;
    core::Settings saved = core::defaultSettings();
    saved.controller.antiWindup = mode;
    s.saved = saved;
    const auto r = run(s);
    const auto host = sim::runHostNative(s);
    ASSERT_EQ(r.telemetry.records.size(), host.telemetry.records.size());
    for (size_t k = 0; k < r.telemetry.records.size(); ++k) {
      EXPECT_LE(std::fabs(r.telemetry.records[k].y - host.telemetry.records[k].y), 0.0101) << k;
    }
  }
}

hil::HilConfig configWith(const std::string& firmware) {
  sim::Scenario s;
  s.duration = 2;
  return hil::hilConfigFor(s, firmware);
}

std::string errorOf(const hil::HilConfig& c) {
  try {
    hil::runHil(c);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

std::string writeFile(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(HilErrors, MissingOrUnreadableFirmwareIsReported) {
  EXPECT_NE(errorOf(configWith("/nonexistent/lazo.hex")).find("missing or unreadable"),
            std::string::npos);
  const auto garbage = writeFile("garbage.hex", "this is not an Intel hex file\n");
  EXPECT_NE(errorOf(configWith(garbage)).find("not an Intel hex record"), std::string::npos);
}

TEST(HilErrors, FirmwareThatStopsPrintingIsReported) {
  // rjmp .-2 at address 0: runs forever, prints nothing.
  const auto loop = writeFile("loop.hex", ":02000000FFCF30\n:00000001FF\n");
  const std::string why = errorOf(configWith(loop));
  EXPECT_NE(why.find("printed nothing"), std::string::npos) << why;
}

TEST(HilErrors, FirmwareThatHaltsIsReported) {
  // cli; sleep: sleeping with interrupts off never wakes up.
  const auto halt = writeFile("halt.hex", ":04000000F894889553\n:00000001FF\n");
  const std::string why = errorOf(configWith(halt));
  EXPECT_FALSE(why.empty());
  EXPECT_TRUE(why.find("stopped") != std::string::npos || why.find("crashed") != std::string::npos)
      << why;
}

}  // namespace

namespace {

TEST(HilTrace, VcdHoldsThePinTheAdcAndTheUart) {
  lazo::sim::Scenario s;
  s.duration = 3;  // PWM leaves saturation after about 2 s
  auto config = lazo::hil::hilConfigFor(s);
  config.vcdPath = ::testing::TempDir() + "lazo_trace.vcd";
  std::remove(config.vcdPath.c_str());
  lazo::hil::runHil(config);
  std::ifstream in(config.vcdPath);
  ASSERT_TRUE(in.good()) << "no VCD written at " << config.vcdPath;
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* name : {"PD6_pwm", "ADC_trigger_mux", "UART0_tx", "PD7_switch"}) {
    EXPECT_NE(text.find(name), std::string::npos) << name;
  }
  // Value changes of the 1-bit PD6 signal (id '!'): "0!" and "1!" lines, many PWM periods.
  size_t edges = 0;
  for (size_t p = text.find("\n1!"); p != std::string::npos; p = text.find("\n1!", p + 1)) ++edges;
  EXPECT_GT(edges, 100u);
}

}  // namespace
