// Foreign images on the simulated bench: tests/hil/foreign/foreign_sketch.c, bare-metal C
// without a lazo descriptor, built in the AVR tree (build/avr/foreign). Each figure the harness
// measures is asserted against the closed form of that program's own timing, with the tolerance
// and its reason stated; footprints against avr-size. Fails, never skips, when an image is missing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>

#include "host/hil/hil_timing.hpp"
#include "host/hil/simavr_board.hpp"
#include "host/hil/sketch_run.hpp"
#include "host/sim/scenario.hpp"
#include "host/telemetry/plotter_parser.hpp"

namespace {

using namespace lazo;

constexpr double kCyclesPerUs = 16.0;
// foreign_sketch.c: a conversion of 13 ADC clocks at 16 MHz / 128 (1,664 cycles; the first one
// after the ADC is enabled takes 25 clocks, 3,200) and its 2,500 x 4-cycle busy delay.
constexpr double kConversionUs = 13 * 128 / kCyclesPerUs;
constexpr double kFirstConversionUs = 25 * 128 / kCyclesPerUs;
constexpr double kDelayUs = 2500 * 4 / kCyclesPerUs;

std::string image(const std::string& name) {
  const std::string path = std::string(LAZO_FOREIGN_DIR) + "/" + name;
  if (!std::ifstream(path).good()) {
    throw std::runtime_error(path + " is missing: the AVR build makes it (tests/hil/foreign)");
  }
  return path;
}

hil::HilConfig configFor(const std::string& path, double seconds) {
  sim::Scenario s;
  s.duration = seconds;
  hil::HilConfig c = hil::hilConfigFor(s, path);
  return hil::sketchConfig(c, hil::SketchOptions());
}

// avr-size -A's sections of an .elf: the independent reference for the footprint.
std::map<std::string, uint32_t> sections(const std::string& elf) {
  std::map<std::string, uint32_t> out;
  FILE* p = ::popen(("avr-size -A " + elf).c_str(), "r");
  if (!p) throw std::runtime_error("cannot run avr-size");
  char name[64];
  unsigned size = 0, address = 0;
  char line[256];
  while (std::fgets(line, sizeof line, p)) {
    if (std::sscanf(line, "%63s %u %u", name, &size, &address) == 3) out[name] = size;
  }
  ::pclose(p);
  return out;
}

TEST(ForeignImage, SamplesOnItsTimersGridAndWritesThePwmAfterItsConversionAndDelay) {
  const hil::HilConfig c = configFor(image("foreign_grid.elf"), 12);
  const hil::HilResult r = hil::runHil(c);
  // Timer1 in CTC mode, 25,000 counts of 64 cycles: exactly 100 ms. Tolerance 0.01 us on the
  // fitted period (rounding of the fit over 120 instants); 10 us on the largest deviation: the
  // compare interrupt waits for the instruction in progress and for a UART interrupt ahead of it
  // (under 100 cycles), and the loop polls its flag (a few cycles).
  const hil::GridFit g = hil::fitGrid(r.outputSampleCycles, 100000.0);
  EXPECT_NEAR(g.periodUs, 100000.0, 0.01);
  EXPECT_LT(g.fitDeviationUs, 10.0);
  EXPECT_LT(g.nominalDeviationUs, 10.0);
  EXPECT_NEAR(g.driftSecondsPerMinute, 0.0, 0.01 / 100000.0 * 60);     // the period's 0.01 us
  EXPECT_EQ(r.outputConversions.size(), r.outputSampleCycles.size());  // one conversion a sample
  // Latency: the conversion and the busy delay, closed form 729 us (833 us for the first, with
  // its 25-clock conversion); tolerance +0..+20 us: the PI step in 32-bit integers between the
  // delay and the write (and a UART interrupt in between).
  ASSERT_GE(r.pwmWriteLatency.size(), 100u);
  for (size_t k = 0; k < r.pwmWriteLatency.size(); ++k) {
    const double us = double(r.pwmWriteLatency[k]) / kCyclesPerUs;
    const double expected = (k == 0 ? kFirstConversionUs : kConversionUs) + kDelayUs;
    EXPECT_GE(us, expected) << k;
    EXPECT_LE(us, expected + 20) << k;
  }
  // Flash and RAM against avr-size (the image's highest address is .text + .data).
  const auto s = sections(c.firmware);
  EXPECT_EQ(r.flashBytes, s.at(".text") + (s.count(".data") ? s.at(".data") : 0));
  ASSERT_TRUE(r.ramBytes.has_value());
  EXPECT_EQ(*r.ramBytes, (s.count(".data") ? s.at(".data") : 0) + s.at(".bss"));
  EXPECT_EQ(r.serialWriteNotMeasured,
            "the image has no HardwareSerial::write: not the Arduino core's Serial");
}

TEST(ForeignImage, ADelayTimedLoopDriftsByItsBody) {
  const hil::HilConfig c = configFor(image("foreign_delay.hex"), 12);
  const hil::HilResult r = hil::runHil(c);
  // After each sample a busy delay of 1,600,000 cycles (100 ms): the period is 100 ms + the
  // conversion + the 10,000-cycle delay (729 us) + the rest of the body; tolerance +0..+500 us
  // for that rest: the PI step, the formatting of three fields (32-bit divisions, ~6,000 cycles)
  // and the UART's 22 interrupts. The drift follows from the same bounds.
  const hil::GridFit g = hil::fitGrid(r.outputSampleCycles, 100000.0);
  const double least = 100000.0 + kConversionUs + kDelayUs;
  EXPECT_GE(g.periodUs, least);
  EXPECT_LE(g.periodUs, least + 500);
  EXPECT_GE(g.driftSecondsPerMinute, (least - 100000.0) / 100000.0 * 60);
  EXPECT_LE(g.driftSecondsPerMinute, (least + 500 - 100000.0) / 100000.0 * 60);
  // Off the nominal grid by the drift accumulated over the run: (instants - 1) x the excess.
  const double excess = g.periodUs - 100000.0;
  EXPECT_NEAR(g.nominalDeviationUs, double(g.instants - 1) * excess, g.fitDeviationUs + 1);
  EXPECT_FALSE(r.ramBytes.has_value());  // a .hex has no sections
  EXPECT_EQ(r.serialWriteNotMeasured, "no symbols: a .hex");
}

TEST(ForeignImage, OneThatNeverConvertsA2IsToldSoWithinThreeSeconds) {
  const hil::HilConfig c = configFor(image("foreign_no_a2.hex"), 48);
  try {
    hil::runHil(c);
    FAIL() << "ran to its end";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(),
                 "the image never converted A2 in 3 s: it does not read the plant's output (is "
                 "analogRead on A2?)");
  }
}

TEST(ForeignImage, ItsOutputPinIsWhereverItReadsThePlant) {
  // The image that converts A0 instead of A2, wired so: the loop closes (its first edge reaches
  // 3.5 V within 5 %), one conversion per sample as on A2.
  sim::Scenario s;
  s.duration = 6;
  control::BoundTable bounds(s.plant.model());
  hil::SketchOptions o;
  o.outputPin = "A0";
  const hil::SketchRun run =
      hil::runSketch(hil::hilConfigFor(s, image("foreign_no_a2.hex")), o, true, bounds);
  EXPECT_EQ(run.run.outputConversions.size(), run.run.outputSampleCycles.size());
  EXPECT_GT(run.graded.grade.edges.front().edge.edge.metrics.finalValue, 3.5 * 0.95);
  o.outputPin = "A1";
  EXPECT_THROW(hil::sketchConfig(hil::hilConfigFor(s, image("foreign_no_a2.hex")), o),
               std::invalid_argument);
}

TEST(ForeignImage, OneThatNeverDrivesPin6IsToldSoWithinThreeSeconds) {
  const hil::HilConfig c = configFor(image("foreign_no_pwm.hex"), 48);
  try {
    hil::runHil(c);
    FAIL() << "ran to its end";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(),
                 "the image never drove pin 6 in 3 s: it does not drive the plant's input (is "
                 "analogWrite on pin 6?)");
  }
}

TEST(ForeignImage, ItsLinesAreGradedOnItsOwnReference) {
  sim::Scenario s;
  s.duration = 24;
  control::BoundTable bounds(s.plant.model());
  const hil::SketchRun run = hil::runSketch(hil::hilConfigFor(s, image("foreign_grid.hex")),
                                            hil::SketchOptions(), true, bounds);
  // Its square wave: 3.5 V for 60 samples, then 1 V (printed to two decimals: 3.50, 1.00).
  ASSERT_EQ(run.graded.grade.edges.size(), 4u);
  for (size_t k = 1; k < 4; ++k) {
    const auto& e = run.graded.grade.edges[k].edge.edge;
    EXPECT_NEAR(e.t, 6.0 * double(k), 1e-3) << k;
    EXPECT_DOUBLE_EQ(e.to, k % 2 ? 1.0 : 3.5) << k;
  }
  EXPECT_EQ(run.lines.rejected.size(), 0u);
  EXPECT_EQ(run.graded.measures.parsed, run.graded.measures.sampling.instants);
}

// u as the plant saw it (the mean PWM voltage over each sample period) against the u the image
// prints for that sample, OCR / 255 x 5 V to two decimals (truncated: 0.01 V). Tolerance: that,
// plus pin 6's fast PWM duty (OCR + 1)/256 against OCR/255 (up to 0.02 V), plus the part of the
// period (its 0.73-ms latency of 100.7 ms) that still held the previous u.
void expectPrintedDuty(const std::string& path, int pin, double pwmTolerance) {
  sim::Scenario s;
  s.duration = 12;
  control::BoundTable bounds(s.plant.model());
  hil::SketchOptions o;
  o.pwmPin = pin;
  const hil::SketchRun run = hil::runSketch(hil::hilConfigFor(s, path), o, true, bounds);
  ASSERT_GE(run.samples.size(), 100u);
  ASSERT_GE(run.lines.records.size(), run.samples.size());
  for (size_t k = 1; k < run.samples.size(); ++k) {
    const double printed = *run.lines.records[k].get("u");
    const double before = *run.lines.records[k - 1].get("u");
    const double tolerance = 0.01 + pwmTolerance + 0.0075 * std::fabs(printed - before);
    EXPECT_NEAR(run.samples[k].u, printed, tolerance) << k;
  }
  // And the loop closes on that pin: the output reaches its 3.5 V reference within 5 %.
  EXPECT_GT(run.graded.grade.edges.front().edge.edge.metrics.finalValue, 3.5 * 0.95);
}

TEST(ForeignImage, ThePlantSeesTheDutyItPrintsOnPin6) {
  expectPrintedDuty(image("foreign_delay.hex"), 6, 0.02);
}

TEST(ForeignImage, ThePlantSeesTheDutyItPrintsOnPin9PhaseCorrect) {
  // Timer1 phase correct, which simavr 1.6 does not simulate: the harness applies OCR1A / 255.
  expectPrintedDuty(image("foreign_pin9.hex"), 9, 0.0);
}

TEST(PlotterLines, TheSerialPlottersForms) {
  const auto cols = telemetry::defaultPlotterColumns();
  const auto a = telemetry::parsePlotterLine("r:1.0\ty:2.0\tu:3.0", cols);
  ASSERT_TRUE(a);
  EXPECT_DOUBLE_EQ(a->at("r"), 1.0);
  EXPECT_DOUBLE_EQ(a->at("u"), 3.0);
  const auto b = telemetry::parsePlotterLine("ref:2.5, out:1.25 ctl:0.5\r", cols);
  ASSERT_TRUE(b);
  EXPECT_DOUBLE_EQ(b->at("out"), 1.25);
  const auto c = telemetry::parsePlotterLine("3.5 1.2,0.7", cols);
  ASSERT_TRUE(c);
  EXPECT_DOUBLE_EQ(c->at("y"), 1.2);
  const auto d = telemetry::parsePlotterLine("1 2", telemetry::parsePlotterColumns("y,u"));
  ASSERT_TRUE(d);
  EXPECT_DOUBLE_EQ(d->at("u"), 2.0);
  std::string why;
  EXPECT_FALSE(telemetry::parsePlotterLine("1 2 3 4", cols, &why));
  EXPECT_EQ(why, "more bare numbers than the 3 named columns (--columns)");
  EXPECT_FALSE(telemetry::parsePlotterLine("r:abc", cols, &why));
  EXPECT_EQ(why, "the value of 'r' is not a number: 'abc'");
  EXPECT_FALSE(telemetry::parsePlotterLine("Setup done", cols, &why));
  EXPECT_FALSE(telemetry::parsePlotterLine("r:nan", cols, &why));
  EXPECT_THROW(telemetry::parsePlotterColumns("r,,u"), std::invalid_argument);
  EXPECT_THROW(telemetry::parsePlotterColumns("r,y,r"), std::invalid_argument);
}

// The Arduino PID library's names: Setpoint is r, Input y, Output u (--names).
TEST(PlotterLines, PrintedNamesStandForLazosNames) {
  std::vector<telemetry::UartByte> bytes;
  double t = 0;
  for (char ch : std::string("Setpoint:2.50 Input:2.41 Output:3.10\nSetpoint:1.00\n"))
    bytes.push_back({t += 0.01, ch});
  auto p = telemetry::decodePlotter(bytes, telemetry::defaultPlotterColumns());
  telemetry::applyPlotterNames(p, telemetry::parsePlotterNames("r=Setpoint,y=Input,u=Output"));
  ASSERT_EQ(p.records.size(), 2u);
  EXPECT_DOUBLE_EQ(*p.records[0].get("r"), 2.5);
  EXPECT_DOUBLE_EQ(*p.records[0].get("y"), 2.41);
  EXPECT_DOUBLE_EQ(*p.records[0].get("u"), 3.1);
  EXPECT_DOUBLE_EQ(*p.records[1].get("r"), 1.0);
  EXPECT_FALSE(p.records[1].get("y"));
  for (const char* bad : {"q=Setpoint", "r=", "r", "r=Set point", "r=A,r=B", "r=A,y=A"}) {
    EXPECT_THROW(telemetry::parsePlotterNames(bad), std::invalid_argument) << bad;
  }
  try {
    telemetry::parsePlotterNames("r=Setpoint,x=Input");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "--names: 'x' in 'r=Setpoint,x=Input' is none of lazo's names r, y, u");
  }
}

TEST(PlotterLines, RejectedLinesAreCountedAndKept) {
  std::vector<telemetry::UartByte> bytes;
  double t = 0;
  for (char ch : std::string("hello\nr:1\ty:2\n#boot\n\n4 5 6\nr:1\ty:"))
    bytes.push_back({t += 0.01, ch});
  const auto p = telemetry::decodePlotter(bytes, telemetry::defaultPlotterColumns());
  EXPECT_EQ(p.records.size(), 2u);
  EXPECT_EQ(p.replies.size(), 1u);
  ASSERT_EQ(p.rejected.size(), 2u);  // "hello" and the unterminated tail
  EXPECT_EQ(p.rejected[0].line.text, "hello");
  EXPECT_EQ(p.rejected[1].why, "unterminated at the end");
  EXPECT_EQ(p.lines, 5u);
}

}  // namespace
