// Arduino UNO entry point: the seed's PI loop on the portable core, bare metal.
#include <avr/io.h>
#include <avr/wdt.h>

#include "firmware/core/application.hpp"
#include "hal/hal.hpp"

#ifndef LAZO_ANTI_WINDUP
#define LAZO_ANTI_WINDUP kNone
#endif

// After a watchdog reset the watchdog stays on at 15 ms: turn it off before the C runtime starts.
extern "C" void disableWatchdogEarly() __attribute__((naked, used, section(".init3")));
extern "C" void disableWatchdogEarly() {
  MCUSR = 0;
  wdt_disable();
}

namespace {
lazo::core::Application<lazo::core::AntiWindup::LAZO_ANTI_WINDUP> app;
}

int main() {
  lazo::hal::init();
  for (;;) app.onSample(lazo::hal::waitForSample());
}
