// A file with board literals planted in it, for the test that the scan catches them
// (tests/CMakeLists.txt: board_literals_catches_planted). Comments say 1023, 5.0 and ts = 0.1
// freely: they are not code.
#include <cstdio>

namespace {
const char* kText = "5.0 V over 1024 steps at 9600 baud";  // strings are not code either
char buf[256];                                             // nor a buffer's size
double ts = 0.1;                                           // 1: the sample period
const double lsb = 5.0 / 1024;                             // 2 and 3: the supply and the steps
const int top = 255;                                       // 4: the PWM's top
const double tsUs = 100000.0;                              // 5: Ts in us
const double slots = 3.0 / 0.1;                            // 6: Ts as a divisor
const double fraction = 0.1 * 3;                           // a fraction is not Ts
}  // namespace
