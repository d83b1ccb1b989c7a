# cmake -DLAZO=... -DCXX=... -DAVR_CXX=... -DROOT=... -DWORK=... -P emitted_header_compiles.cmake
# Writes a header with `lazo design --emit-header`, then compiles a check against it with the host
# compiler (the constants must be the ones voltsPerVoltToGainQ15 gives) and the firmware core
# with avr-g++. Fails on any step.
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(header "${WORK}/controller_constants.hpp")
execute_process(COMMAND "${LAZO}" design --emit-header "${header}" RESULT_VARIABLE rc
                OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS "${header}")
  message(FATAL_ERROR "lazo design --emit-header failed (${rc}): ${err}")
endif()
file(WRITE "${WORK}/check.cpp" [=[
#include "firmware/core/controller_record.hpp"
namespace cc = lazo::core::controller_constants;
// The design's record: the PI searched on the square wave (README: K 3.366, z0 0.921, clamp-state).
static_assert(cc::kGain > 3.36 && cc::kGain < 3.37, "K about 3.366");
static_assert(cc::kZero > 0.9205 && cc::kZero < 0.9215, "z0 about 0.921");
static_assert(cc::kAntiWindup == lazo::core::AntiWindup::kClampState, "the search's policy");
static_assert(lazo::core::defaultControllerRecord().piG0Q15 ==
                  lazo::core::voltsPerVoltToGainQ15(cc::kGain),
              "the record's Q15 of K");
int main() { return 0; }
]=])
execute_process(COMMAND "${CXX}" -std=c++14 -Wall -Werror -fsyntax-only -I "${ROOT}"
                        -I "${ROOT}/hal/host"
                        "-DLAZO_CONTROLLER_HEADER=\"${header}\"" "${WORK}/check.cpp"
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the emitted header does not compile on the host:\n${err}")
endif()
if(NOT AVR_CXX)
  message(FATAL_ERROR "avr-g++ not found: cannot prove the firmware accepts the header")
endif()
execute_process(COMMAND "${AVR_CXX}" -std=c++14 -Os -mmcu=atmega328p -DF_CPU=16000000UL
                        -fno-exceptions -fno-rtti -fsyntax-only -Wall -Werror -I "${ROOT}"
                        -I "${ROOT}/hal/avr"
                        "-DLAZO_CONTROLLER_HEADER=\"${header}\"" "${ROOT}/firmware/core/application.cpp"
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the firmware core does not compile with the emitted header:\n${err}")
endif()
