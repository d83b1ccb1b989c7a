// Arduino sketches graded on the simulated bench: the students' sketches of tests/sketches and
// the Arduino library's SeedExperiment example (tests/arduino), built by arduino-builder (the
// fixtures of this test). Each figure against an independent reference, tolerance stated.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "host/hil/hil_timing.hpp"
#include "host/hil/sketch_run.hpp"
#include "host/sim/scenario.hpp"
#include "tests/support/lazo_command.hpp"

namespace {

using namespace lazo;

std::string existing(const std::string& path) {
  if (!std::ifstream(path).good()) {
    throw std::runtime_error(path + " is missing: its arduino-builder test makes it");
  }
  return path;
}

std::string sketch(const std::string& name, const std::string& extension) {
  return existing(std::string(LAZO_SKETCHES_DIR) + "/" + name + "/" + name + ".ino" + extension);
}

hil::SketchRun runOf(const std::string& image, double seconds, const std::string& profile = "") {
  sim::Scenario s;
  s.duration = seconds;
  control::BoundTable bounds(s.plant.model());
  hil::SketchOptions o;
  o.profileSymbol = profile;
  return hil::runSketch(hil::hilConfigFor(s, image), o, true, bounds);
}

// The best-fitting period of the times of a run's printed lines (their last byte).
double linePeriodUs(const hil::SketchRun& r) {
  std::vector<uint64_t> cycles;
  for (const auto& line : r.lines.records) cycles.push_back(uint64_t(std::llround(line.t * 16e6)));
  return hil::fitGrid(cycles, 100000.0).periodUs;
}

TEST(Sketches, ADelay100LoopDriftsByItsLoopsOwnWork) {
  const hil::SketchRun r = runOf(sketch("delay_loop", ".elf"), 12);
  const hil::GridFit& g = r.graded.measures.sampling;
  // Closed-form floor: delay(100) ends at least 100 ms after its call, and the loop converts A2
  // once (13 ADC clocks at 125 kHz: 104 us) besides. Ceiling: the loop's own work within 2 ms
  // (32,000 cycles: a dozen float operations of 110..470 cycles, three printFloat calls, 22
  // HardwareSerial::write calls, analogRead's 1,800 cycles: about 15,000 cycles).
  EXPECT_GT(g.periodUs, 100000.0 + 104.0);
  EXPECT_LT(g.periodUs, 100000.0 + 2000.0);
  EXPECT_NEAR(g.driftSecondsPerMinute, (g.periodUs - 100000.0) / 100000.0 * 60, 1e-9);
  // Independent of the ADC: its lines, one a loop, come at the same period (their 22 bytes leave
  // at 9600 baud from the moment they are written, a constant lag): within 5 us.
  EXPECT_NEAR(linePeriodUs(r), g.periodUs, 5.0);
  // Off the nominal grid by the drift accumulated: (instants - 1) x the excess, within the
  // fit's own largest deviation.
  EXPECT_NEAR(g.nominalDeviationUs, double(g.instants - 1) * (g.periodUs - 100000.0),
              g.fitDeviationUs + 1.0);
  // One line a sample (the last instant's line may come after the run's end).
  EXPECT_GE(r.graded.measures.parsed + 1, g.instants);
  EXPECT_LE(r.graded.measures.parsed, g.instants);
}

TEST(Sketches, AMillisScheduledLoopStaysOnTheGrid) {
  const hil::SketchRun r = runOf(sketch("millis_loop", ".elf"), 24);
  const hil::GridFit& g = r.graded.measures.sampling;
  // millis() steps by 1.024 ms with a fractional catch-up, exact on average: the best-fitting
  // period is 100 ms within 2 us (240 instants, each within a millisecond of the grid: the
  // fit's slope error is below 1 us), every instant within 1.1 ms (one millis() step and the
  // loop's polling) of the fitted grid, no drift.
  EXPECT_NEAR(g.periodUs, 100000.0, 2.0);
  EXPECT_LT(g.fitDeviationUs, 1100.0);
  EXPECT_NEAR(g.driftSecondsPerMinute, 0.0, 2.0 / 100000.0 * 60);
  // HardwareSerial::write, entry to return: 9600 baud drains the 22-byte lines long before the
  // next, so the 64-byte buffer never fills and no call waits: each is a few hundred cycles.
  ASSERT_TRUE(r.graded.measures.serialWriteNotMeasured.empty());
  EXPECT_EQ(r.graded.measures.serialWrite.calls, r.graded.measures.bytes);
  EXPECT_LT(r.graded.measures.serialWrite.maxCycles, 1000u);
}

TEST(Sketches, SeedExperimentGradesTheSameAsALazoImageAndAsAForeignOne) {
  const std::string hex = existing(LAZO_SEED_EXPERIMENT_HEX);
  sim::Scenario s;
  s.duration = 24;
  control::BoundTable bounds(s.plant.model());
  const hil::HilConfig lazoConfig = hil::hilConfigFor(s, hex);
  const hil::GradedImage asLazo =
      hil::gradeLazoRun(lazoConfig, hil::runHil(lazoConfig), hil::GradeSpecs(), bounds);
  const hil::SketchRun asForeign = hil::runSketch(lazoConfig, hil::SketchOptions(), true, bounds);
  const auto& a = asLazo.grade.edges;
  const auto& b = asForeign.graded.grade.edges;
  ASSERT_EQ(a.size(), 4u);
  ASSERT_EQ(a.size(), b.size());
  // The same run: y at the same conversions, r from the same lines. Times: the lazo image's
  // samples are k x 0.1 s, the foreign reading takes the instants, 2.7 us off that grid at most.
  for (size_t k = 0; k < a.size(); ++k) {
    const auto& x = a[k].edge.edge;
    const auto& y = b[k].edge.edge;
    EXPECT_NEAR(x.t, y.t, 1e-5) << k;
    EXPECT_DOUBLE_EQ(x.from, y.from) << k;
    EXPECT_DOUBLE_EQ(x.to, y.to) << k;
    EXPECT_EQ(x.metrics.settlingTime.has_value(), y.metrics.settlingTime.has_value()) << k;
    if (x.metrics.settlingTime && y.metrics.settlingTime) {
      EXPECT_NEAR(*x.metrics.settlingTime, *y.metrics.settlingTime, 1e-5) << k;
    }
    EXPECT_DOUBLE_EQ(x.metrics.finalValue, y.metrics.finalValue) << k;
    EXPECT_NEAR(x.metrics.overshootPercent, y.metrics.overshootPercent, 1e-9) << k;
    EXPECT_EQ(a[k].settlingOk, b[k].settlingOk) << k;
  }
  // The seed's PI never settles a falling edge within 2 % (it ends ~50 mV low): FAIL both ways.
  EXPECT_FALSE(asLazo.grade.pass());
  EXPECT_FALSE(asForeign.graded.grade.pass());
}

TEST(SketchCommand, ExitZeroWhenEverySpecIsMetOneWhenOneIsNotTwoForUsage) {
  // The state feedback settles every edge within 1.02x the bound (< 3.6 s) with < 0.1 %: PASS.
  const std::string files = " --no-plot --csv " + ::testing::TempDir() + "grade.csv --lines " +
                            ::testing::TempDir() + "grade.txt";
  const auto pass = lazo::test::runLazo(
      "hil --grade --controller state-feedback --duration 24 --no-compare --json" + files, false);
  EXPECT_EQ(pass.status, 0) << pass.out;
  const auto j = nlohmann::json::parse(pass.out);
  EXPECT_TRUE(j.at("grade").at("pass").get<bool>());
  // The seed's PI: its falling edges never settle: FAIL, exit 1, the reason on stderr.
  const auto fail = lazo::test::runLazo("hil --grade --duration 24 --no-compare" + files);
  EXPECT_EQ(fail.status, 1) << fail.out;
  EXPECT_NE(fail.out.find("overall: FAIL"), std::string::npos) << fail.out;
  EXPECT_NE(fail.out.find("graded FAIL (a spec missed)"), std::string::npos) << fail.out;
  // A foreign image with settings to save: a usage error.
  const auto usage = lazo::test::runLazo("hil --firmware " + std::string(LAZO_SEED_EXPERIMENT_HEX) +
                                         " --foreign --gain 2 --duration 1" + files);
  EXPECT_EQ(usage.status, 2) << usage.out;
}

TEST(SketchCommand, VersusPutsTwoImagesSideBySide) {
  const std::string dir = LAZO_FOREIGN_DIR;
  const std::string files = " --no-plot --csv " + ::testing::TempDir() + "versus.csv --lines " +
                            ::testing::TempDir() + "versus.txt";
  const auto r = lazo::test::runLazo("hil --firmware " + dir + "/foreign_grid.hex --versus " + dir +
                                         "/foreign_delay.elf --duration 12 --json" + files,
                                     false);
  EXPECT_EQ(r.status, 1) << r.out;  // both sluggish: neither settles within 5 s
  const auto j = nlohmann::json::parse(r.out);
  const auto& images = j.at("grade").at("images");
  ASSERT_EQ(images.size(), 2u);
  EXPECT_EQ(images[0].at("image"), "foreign_grid.hex");
  EXPECT_EQ(images[1].at("image"), "foreign_delay.elf");
  EXPECT_EQ(images[0].at("edges").size(), images[1].at("edges").size());
  EXPECT_TRUE(images[0].at("measured").at("ram_bytes").is_null());  // a .hex
  EXPECT_FALSE(images[1].at("measured").at("ram_bytes").is_null());
  EXPECT_EQ(j.at("compared_with").at("kind"), "simavr foreign_delay.elf");
}

TEST(SketchCommand, APtyRunsAForeignImageAndGradesIt) {
  const std::string files = " --no-plot --csv " + ::testing::TempDir() + "pty.csv --lines " +
                            ::testing::TempDir() + "pty.txt";
  // --no-wait: no client needed; the pty's notice goes to stderr with --json (dropped here).
  const auto r = lazo::test::runLazo("hil --pty --no-wait --pace 1000 --firmware " +
                                         std::string(LAZO_FOREIGN_DIR) +
                                         "/foreign_grid.hex --duration 3 --json" + files,
                                     false);
  EXPECT_EQ(r.status, 1) << r.out;  // its first edge needs more than 3 s: not met
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j.at("foreign").get<bool>());
  EXPECT_EQ(j.at("reference"), "the r the image prints");
  EXPECT_GE(j.at("grade").at("images").at(0).at("measured").at("sampling").at("instants"), 30);
}

}  // namespace
