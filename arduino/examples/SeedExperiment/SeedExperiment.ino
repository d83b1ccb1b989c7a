// SeedExperiment: the seed's experiment, a PI loop around an RC plant, run by the lazo core.
//
// Wiring (Arduino UNO):
//   pin 6 (PWM)  -> the plant's input: the control signal u, 0..5 V as analogWrite 0..255
//   A2           <- the plant's output y
//   A1           <- the potentiometer's wiper: the reference r when the switch is HIGH
//   pin 7        <- the mode switch (read every 500 ms): HIGH = r from the potentiometer,
//                   1..3.5 V; LOW = a square wave, 3.5 V for 6 s then 1 V (12-s period)
//
// Every 100 ms the sketch reads y and the potentiometer, computes the PI's output
//   u(k) = u(k-1) + K e(k) - K z0 e(k-1),  e = r - y,  K = 1.5996, z0 = 0.9594
// writes it to pin 6 and prints a line such as "r:3.50  y:2.91  u:4.12" (tab separated).
//
// Tools > Serial Plotter (9600 baud) plots r, y and u as they come. Tools > Serial Monitor (9600
// baud, line ending "Newline") sends the bench link's commands, one per line:
//   ?            the whole state          k 1.6 0.9594   the PI's K and z0
//   aw clamp-state   anti-windup          ref pot | square | switch | 2.5   the reference
//   u 2.5        hold u at 2.5 V (loop open)   auto   back to closed loop
//   save / load / defaults   settings in EEPROM
// Replies start with '#' and hold no "name:value" field: the Serial Plotter plots only r, y, u.
// Opening either window resets the UNO: "#boot" lines, then the loop goes on where it was (a
// warm start: the live settings, saved or not, the mode and the sample count survive in RAM; a
// power cycle starts from what `save` stored). Any line ending works (LF, CR, CRLF).
//
// Sampling: lazo paces the samples with micros(), on a 100-ms grid but not as exactly as lazo's
// bare-metal firmware (a hardware timer there): within about 5 microseconds. Keep loop() as it is:
// anything else it does must take well under 1 ms.
#include <lazo.h>

// The default settings (the seed's PI), in flash; lazo's host tools read them from the .hex.
const lazo::core::ImageDescriptor kDescriptor PROGMEM = lazo::core::imageDescriptor();

lazo::core::Application app;  // the controller, the telemetry and the command link

void setup() {
  lazo::hal::init();                 // pins, Serial at 9600 baud, the watchdog (500 ms)
  app.begin(&kDescriptor.defaults);  // settings: after a reset, from RAM, EEPROM or the defaults
}

void loop() {
  lazo::hal::Sample sample;
  if (lazo::hal::waitForWork(sample)) {
    app.onSample(sample);  // every 100 ms: control step, PWM, telemetry line
  } else {
    app.onIdle();  // between samples: received commands, replies, EEPROM writes
  }
}
