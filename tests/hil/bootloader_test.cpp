// The simulated UNO with the UNO's bootloader in front of the application (Optiboot 4.4, built
// from Debian's arduino-core-avr source): the reset causes the firmware reports behind it, which
// clears MCUSR, and the bootloader's wait after an external reset. The wait's reference comes from
// optiboot.c: after an external reset it flashes the LED LED_START_FLASHES = 3 times (6 half
// periods of Timer1 at F_CPU / 1024 counting 976 ticks: 6 x 976 / 15625 s = 374.8 ms), then waits
// for avrdude with the watchdog at 1 s (simavr's watchdog oscillator is 128 kHz: 2048 << 6 cycles
// of it, 1.024 s), and starts the application through that watchdog's reset: 1.399 s in all.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "host/hil/simavr_board.hpp"
#include "host/sim/scenario.hpp"
#include "host/telemetry/telemetry_parser.hpp"

namespace {

using namespace lazo;

constexpr double kBootloaderWaitS = 6 * 976 / 15625.0 + (2048 << 6) / 128000.0;  // 1.3988 s
// The application's start before its boot line: the supply's eight conversions (the first of 25
// ADC clocks, then 13, at 125 kHz).
constexpr double kStartS = (25 + 7 * 13) / 125e3;
// The boot line's end: "\r\n#boot lazo v=0.5 reset=external start=warm\r\n", 46 bytes of simavr
// 1.6's 18,311 cycles (toolchain.md).
constexpr double kBootLineS = 46 * 18311 / 16e6;

struct Boot {
  double t;
  std::string reset, start;
};

std::vector<Boot> bootsOf(const telemetry::Telemetry& tm) {
  std::vector<Boot> boots;
  for (const auto& line : tm.replies) {
    auto f = telemetry::replyFields(line.text);
    if (f["tag"] == "boot") boots.push_back({line.t, f["reset"], f["start"]});
  }
  return boots;
}

hil::HilConfig withBootloader(const sim::Scenario& s) {
  hil::HilConfig c = hil::hilConfigFor(s);
  c.bootloader = hil::defaultBootloaderPath();
  return c;
}

TEST(UnoBootloader, ResetCausesBehindOptibootForPowerOnExternalAndWatchdog) {
  sim::Scenario s;
  s.duration = 12;
  hil::HilConfig c = withBootloader(s);
  c.events.push_back({hil::Event::Kind::kReset, 3.0, ""});
  c.events.push_back({hil::Event::Kind::kHang, 7.0, "timer"});
  const hil::HilResult r = hil::runHil(c);
  const auto boots = bootsOf(r.telemetry);
  ASSERT_EQ(boots.size(), 3u);
  EXPECT_EQ(boots[0].reset, "power-on");
  EXPECT_EQ(boots[0].start, "cold");
  EXPECT_EQ(boots[1].reset, "external");
  EXPECT_EQ(boots[1].start, "warm");
  // The reset pin starts the bootloader's wait: the boot line ends that wait, the application's
  // start (its supply measurement) and the line's transmission later.
  EXPECT_NEAR(boots[1].t - 3.0, kBootloaderWaitS + kStartS + kBootLineS, 0.002);
  EXPECT_EQ(boots[2].reset, "watchdog");
  EXPECT_EQ(boots[2].start, "warm");
  // The watchdog's two 250-ms timeouts (2 x 32768 cycles of 128 kHz: 0.512 s) after the last
  // kick, at the end of the sample at 7.0 s (its conversions take 0.52 ms, the hang comes after
  // them); Optiboot then starts the application at once (no external reset).
  EXPECT_NEAR(boots[2].t - 7.0, 0.0007 + 0.512 + kStartS + kBootLineS, 0.002);
  // Time in the bootloader: the one wait, and a few microseconds at the other two starts.
  EXPECT_NEAR(r.bootloaderSeconds, kBootloaderWaitS, 0.002);
  EXPECT_EQ(r.resets, 1u);
}

TEST(UnoBootloader, OpeningThePortRunsTheBootloaderFirst) {
  sim::Scenario s;
  s.duration = 3;
  hil::HilConfig c = withBootloader(s);
  c.startWithOpen = true;
  const hil::HilResult r = hil::runHil(c);
  EXPECT_NEAR(r.bootloaderSeconds, kBootloaderWaitS, 0.002);
  // The first sample: the bootloader's wait, then the application's first period (100 ms).
  EXPECT_NEAR(double(r.tick0Cycle) / hil::kCpuHz, kBootloaderWaitS + 0.1, 0.003);
  const auto boots = bootsOf(r.telemetry);
  ASSERT_EQ(boots.size(), 1u);
  EXPECT_EQ(boots[0].reset, "power-on");  // the board was not running before: RAM is garbage
  EXPECT_EQ(r.telemetry.records.size(), 30u);
}

TEST(UnoBootloader, LiveSettingsSurviveAnExternalResetNotAPowerCycle) {
  // Told K 2.4 (not saved), reset at 3 s (a port's open), power-cycled at 7 s.
  sim::Scenario s;
  s.duration = 10;
  s.sends = {{1.0, "k 2.4 0.9594\r"}};  // the Serial Monitor's "Carriage return" line ending
  hil::HilConfig c = withBootloader(s);
  c.events.push_back({hil::Event::Kind::kReset, 3.0, ""});
  c.events.push_back({hil::Event::Kind::kPowerCycle, 7.0, ""});
  const hil::HilResult r = hil::runHil(c);
  std::vector<std::string> gains;
  for (const auto& line : r.telemetry.replies) {
    auto f = telemetry::replyFields(line.text);
    if (f["tag"] == "pi") gains.push_back(f["k"]);
  }
  // At the start, the acknowledgement, after the reset, after the power cycle.
  ASSERT_EQ(gains.size(), 4u);
  EXPECT_EQ(gains[0], "1.5995");
  EXPECT_EQ(gains[1], "2.4000");
  EXPECT_EQ(gains[2], "2.4000");
  EXPECT_EQ(gains[3], "1.5995");
  const auto boots = bootsOf(r.telemetry);
  ASSERT_EQ(boots.size(), 3u);
  EXPECT_EQ(boots[1].reset, "external");
  EXPECT_EQ(boots[2].reset, "power-on");
  EXPECT_EQ(boots[2].start, "cold");
  EXPECT_EQ(r.powerCycles, 1u);
}

TEST(UnoBootloader, SupplyMeasuredAgainstTheBandgap) {
  // Reference: the code of 1.1 V against AVcc, floor(1.1 x 1024 / Vcc), and the firmware's
  // 1.1 V x 1024 / code in mV, printed in centivolts.
  for (const double vcc : {4.75, 5.0, 5.25}) {
    sim::Scenario s;
    s.duration = 1;
    s.supplyVolts = vcc;
    const hil::HilResult r = hil::runHil(withBootloader(s));
    std::string reported;
    for (const auto& line : r.telemetry.replies) {
      auto f = telemetry::replyFields(line.text);
      if (f["tag"] == "out") reported = f["vcc"];
    }
    // simavr 1.6 converts the bandgap as mV x 1023 / AVcc (toolchain.md; the UNO: x 1024), so
    // its code is one lower at some supplies: 236 at 4.75 V, where a UNO reads 237.
    const int code = int(1100 * 1023 / std::lround(vcc * 1000));
    const int millivolts = (1100 * 1024 + code / 2) / code;
    const int centivolts = (millivolts + 5) / 10;
    char expected[16];
    std::snprintf(expected, sizeof expected, "%d.%02d", centivolts / 100, centivolts % 100);
    EXPECT_EQ(reported, expected) << vcc << " V";
  }
}

TEST(UnoBootloader, AnImageReachingIntoTheBootSectionIsRefused) {
  sim::Scenario s;
  s.duration = 1;
  hil::HilConfig c = withBootloader(s);
  c.bootloader = c.firmware;  // an application image is no bootloader for 0x7E00
  EXPECT_THROW(hil::runHil(c), std::runtime_error);
}

TEST(UnoBootloader, SaveStoresPlainTelemetryForTheSerialPlotter) {
  // A lazo tool switched the board to checked lines and saved; after a power cycle the board
  // starts from that record, and prints the Serial Plotter's r/y/u lines (no sample number n).
  sim::Scenario s;
  s.duration = 6;
  s.sends = {{1.0, "tm checked\n"}, {1.5, "save\n"}};
  hil::HilConfig c = withBootloader(s);
  c.events.push_back({hil::Event::Kind::kPowerCycle, 3.0, ""});
  const hil::HilResult r = hil::runHil(c);
  int checkedBefore = 0, plainAfter = 0, checkedAfter = 0;
  for (const auto& rec : r.telemetry.records) {
    if (rec.t > 2.0 && rec.t < 3.0 && rec.sequence >= 0) ++checkedBefore;
    if (rec.t > 3.2) (rec.sequence >= 0 ? checkedAfter : plainAfter)++;
  }
  EXPECT_GE(checkedBefore, 9);
  EXPECT_EQ(checkedAfter, 0);
  EXPECT_GE(plainAfter, 25);
  bool saved = false;
  for (const auto& line : r.telemetry.replies) saved |= line.text.rfind("#ok save", 0) == 0;
  EXPECT_TRUE(saved);
}

TEST(UnoBootloader, TheLoopIsRatiometricToItsSupply) {
  // The reference is a code and the ADC converts against Vcc, the PWM's high level: at 4.75 V
  // the firmware runs the same codes as at 5 V (its telemetry, in volts of a 5.00 V supply, is
  // the same line by line) while the plant's real volts scale by 4.75 / 5 (a closed form; within
  // an ADC step where the two runs' conversions round apart).
  sim::Scenario s;
  s.duration = 6;
  s.supplyVolts = 4.75;
  sim::Scenario ref = s;
  ref.supplyVolts = 5.0;
  const hil::HilResult low = hil::runHil(withBootloader(s));
  const hil::HilResult nominal = hil::runHil(withBootloader(ref));
  const auto& a = low.telemetry.records;
  const auto& b = nominal.telemetry.records;
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_NEAR(a[k].y, b[k].y, 0.0101) << k;  // one ADC step of the print
    EXPECT_NEAR(a[k].u, b[k].u, 0.0201) << k;  // one PWM step
  }
  ASSERT_EQ(low.outputVolts.size(), nominal.outputVolts.size());
  for (size_t k = 10; k < low.outputVolts.size(); ++k) {
    EXPECT_NEAR(low.outputVolts[k], nominal.outputVolts[k] * 4.75 / 5, 5.0 / 1024) << k;
  }
}

}  // namespace
