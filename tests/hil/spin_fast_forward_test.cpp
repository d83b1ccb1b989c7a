// The harness's two speed-ups for Arduino-core images (host/hil/spin_fast_forward.hpp,
// host/hil/phase_correct_timers.hpp). The reference for the fast-forward is the run without it
// (every cycle executed): the same bytes, conversions, PWM periods and latencies, to the cycle.
// The reference for the timer repair is the datasheet's overflow rate.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include "host/hil/phase_correct_timers.hpp"
#include "host/hil/simavr_board.hpp"
#include "host/sim/scenario.hpp"

extern "C" {
#include <sim_avr.h>
}

namespace {

using namespace lazo;

std::string sketchHex(const std::string& name) {
  const std::string path = std::string(LAZO_SKETCHES_DIR) + "/" + name + "/" + name + ".ino.hex";
  if (!std::ifstream(path).good()) {
    throw std::runtime_error(path + " is missing: its arduino-builder test makes it");
  }
  return path;
}

hil::HilResult fastForwardRun(const std::string& image, bool fastForward) {
  sim::Scenario s;
  s.duration = 8;  // the first edge, its settling, and the start of the second
  hil::HilConfig c = hil::hilConfigFor(s, image);
  c.seconds = s.duration;
  c.fastForward = fastForward;
  return hil::runHil(c);
}

void expectTheSameRun(const std::string& image, double minimumShare) {
  const hil::HilResult fast = fastForwardRun(image, true);
  const hil::HilResult every = fastForwardRun(image, false);
  ASSERT_GT(fast.outputSampleCycles.size(), 70u) << image;
  EXPECT_EQ(every.fastForwardedCycles, 0u);
  EXPECT_EQ(fast.cycles, every.cycles);
  EXPECT_EQ(fast.outputSampleCycles, every.outputSampleCycles);
  ASSERT_EQ(fast.outputCodes, every.outputCodes);
  ASSERT_EQ(fast.pinPeriods.size(), every.pinPeriods.size());
  for (size_t k = 0; k < fast.pinPeriods.size(); ++k) {
    ASSERT_EQ(fast.pinPeriods[k].highCycles, every.pinPeriods[k].highCycles) << "period " << k;
    ASSERT_EQ(fast.pinPeriods[k].edges, every.pinPeriods[k].edges) << "period " << k;
  }
  EXPECT_EQ(fast.pwmWriteLatency, every.pwmWriteLatency);
  ASSERT_EQ(fast.uart.size(), every.uart.size());
  for (size_t k = 0; k < fast.uart.size(); ++k) {
    ASSERT_EQ(fast.uart[k].byte, every.uart[k].byte) << "byte " << k;
    ASSERT_EQ(fast.uart[k].t, every.uart[k].t) << "byte " << k;
  }
  const double share = fast.fastForwardedShare();
  EXPECT_GE(share, minimumShare) << image;
  std::printf(
      "[ fast-forward ] %s: %.1f %% of %llu cycles skipped; %.0fx real time (every "
      "cycle: %.0fx)\n",
      image.c_str(), 100 * share, static_cast<unsigned long long>(fast.cycles),
      fast.simulatedSeconds() / fast.wallSeconds, every.simulatedSeconds() / every.wallSeconds);
}

// loop() returns at once until millis() reaches the next start: between Timer0's interrupts
// its passes change nothing, and nearly all of them are skipped.
TEST(FastForward, AMillisScheduledSketchRunsTheSameToTheCycle) {
  expectTheSameRun(sketchHex("millis_loop"), 0.9);
}

// delay() polls micros(), which reads TCNT0: those passes are never skipped; analogRead()'s
// and Serial's waits still are.
TEST(FastForward, ADelaySketchRunsTheSameToTheCycle) {
  expectTheSameRun(sketchHex("delay_loop"), 0.0);
}

// The seed's Listing 1: a scheduler's loop over its tasks goes through its head once a task.
TEST(FastForward, TheSeedsSketchRunsTheSameToTheCycle) {
  expectTheSameRun(sketchHex("seed_listing1"), 0.8);
}

// lazo's own image sleeps between its interrupts: nothing to skip, nothing changed.
TEST(FastForward, TheLazoImageRunsTheSameToTheCycle) {
  expectTheSameRun(hil::hilConfigFor(sim::Scenario{}).firmware, 0.0);
}

// A bare ATmega328P running `rjmp .-2`, Timer1 set up as the Arduino core's init() does: WGM 1
// (phase correct, 8-bit, TOP 0xFF), clock / 64. The datasheet's overflow comes once per
// 2 * TOP * N cycles: 32,640. simavr 1.6 alone overflows at every timer clock (64 cycles).
int overflowsOfTimer1(bool repair, uint64_t cycles) {
  avr_t* avr = avr_make_mcu_by_name("atmega328p");
  if (!avr) throw std::runtime_error("simavr has no atmega328p core");
  avr_init(avr);
  avr->flash[0] = 0xff;  // rjmp .-2
  avr->flash[1] = 0xcf;
  auto write = [avr](uint16_t addr, uint8_t v) {  // as the CPU's store would, through the hooks
    auto& w = avr->io[AVR_DATA_TO_IO(addr)].w;
    if (w.c) {
      w.c(avr, addr, v, w.param);
    } else {
      avr->data[addr] = v;
    }
  };
  constexpr uint16_t kTccr1a = 0x80, kTccr1b = 0x81, kTifr1 = 0x36;
  write(kTccr1a, 0x01);  // WGM10
  write(kTccr1b, 0x03);  // CS11 | CS10
  hil::PhaseCorrectTimers timers;
  timers.attach(avr);
  int overflows = 0;
  while (avr->cycle < cycles) {
    avr_run(avr);
    if (repair) timers.repair(avr);
    if (avr->data[kTifr1] & 1) {
      ++overflows;
      write(kTifr1, 1);  // a one clears the flag
    }
  }
  avr_terminate(avr);
  std::free(avr);
  return overflows;
}

TEST(PhaseCorrectTimers, OverflowAtTheDatasheetsRate) {
  const uint64_t cycles = 3264000;  // 100 datasheet periods
  EXPECT_NEAR(overflowsOfTimer1(true, cycles), 100, 1);
  // What the repair is for: simavr's own rate, one overflow per timer clock (a tenth of them
  // would do to tell it apart).
  EXPECT_GT(overflowsOfTimer1(false, cycles), 5000);
}

}  // namespace
