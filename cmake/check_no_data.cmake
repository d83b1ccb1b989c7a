# cmake -DAVR_SIZE=<avr-size> -DELF=<image> -P check_no_data.cmake
# Fails when the image has initialised RAM (.data): its start-up copy costs flash and time, and
# lazo's objects are all zero-initialised by design (docs/firmware.md, "Memory map").
if(NOT EXISTS "${ELF}")
  message(FATAL_ERROR "the image ${ELF} is missing: build the target firmware_avr")
endif()
execute_process(COMMAND ${AVR_SIZE} -A "${ELF}" OUTPUT_VARIABLE sections RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "avr-size failed on ${ELF}")
endif()
string(REGEX MATCH "\n\\.data[ \t]+([0-9]+)" line "${sections}")
set(bytes "${CMAKE_MATCH_1}")
if(bytes AND NOT bytes EQUAL 0)
  message(FATAL_ERROR "${ELF} has ${bytes} B of .data: a static object with a non-zero "
                      "initial value (avr-nm -S -C ${ELF} | grep ' [dD] ' names it)")
endif()
message(STATUS "${ELF}: no .data")
