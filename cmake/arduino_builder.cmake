# Included by the scripts that run arduino-builder for the UNO (tests/arduino, tests/sketches):
# the defaults of HARDWARE, BUILDER_DIR and FQBN (Debian's arduino-core-avr and arduino-builder),
# and ARDUINO_BUILDER found, or a fatal error naming the packages to install (never a skip).
if(NOT DEFINED HARDWARE)
  set(HARDWARE /usr/share/arduino/hardware)
endif()
if(NOT DEFINED BUILDER_DIR)
  set(BUILDER_DIR /usr/share/arduino-builder)
endif()
if(NOT DEFINED FQBN)
  set(FQBN arduino:avr:uno)
endif()
find_program(ARDUINO_BUILDER arduino-builder)
if(NOT ARDUINO_BUILDER)
  message(FATAL_ERROR "arduino-builder not found: install the Debian packages arduino-builder "
                      "and arduino-core-avr (apt-get install arduino-builder arduino-core-avr; "
                      "tools/setup.sh installs them)")
endif()
if(NOT EXISTS ${HARDWARE}/arduino/avr/platform.txt)
  message(FATAL_ERROR "no Arduino AVR core in ${HARDWARE}/arduino/avr: install the Debian "
                      "package arduino-core-avr (tools/setup.sh installs it)")
endif()
# Debian 12's arduino-core-avr 1.8.7 needs DECIMAL_DIG in WString.cpp, which avr-gcc 5.4's
# <float.h> defines for C99 only, not for C++11 (upstream's avr-gcc 7.3 does): every sketch, Blink
# too, fails without this definition. It has the value <float.h> would give, and is harmless
# where <float.h> defines it (it #undefs first).
set(ARDUINO_BUILDER_PREFS "compiler.cpp.extra_flags=-DDECIMAL_DIG=__DECIMAL_DIG__")
