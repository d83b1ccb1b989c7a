# cmake -DZIP=<lazo.zip> -DWORK=<scratch dir> [-DHARDWARE=<dir>] [-DBUILDER_DIR=<dir>]
#       [-DFQBN=arduino:avr:uno] [-DSKETCH=SeedExperiment] -P compile_sketch.cmake
# Compiles an example of the Arduino library with arduino-builder, as the Arduino IDE does, for
# the UNO: lazo.zip is unpacked into a sketchbook libraries/ folder (what "Add .ZIP Library"
# does), and the example is compiled from there with the platform's own flags (Debian's
# arduino-core-avr: -std=gnu++11 -fpermissive, avr-gcc 5.4). Fails when arduino-builder or the
# AVR core is missing (never skips), when the sketch does not compile, when a source of the
# library was not compiled, on a compiler warning in lazo's sources (-Wall -Wextra: -fpermissive
# turns some errors into warnings), when the image lacks its descriptor, or when the RAM use
# reaches the IDE's "Low memory" threshold (75 %). Reports the flash and RAM figures, also in
# WORK/footprint.txt.
if(NOT DEFINED SKETCH)
  set(SKETCH SeedExperiment)
endif()
include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/arduino_builder.cmake)
if(NOT EXISTS ${ZIP})
  message(FATAL_ERROR "${ZIP} is missing: cmake --build build --target arduino-library")
endif()
find_program(AVR_OBJCOPY avr-objcopy REQUIRED)
find_program(AVR_SIZE avr-size REQUIRED)

# A fresh sketchbook with the library unpacked from the zip.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/libraries ${WORK}/build)
execute_process(COMMAND ${CMAKE_COMMAND} -E tar xf ${ZIP} WORKING_DIRECTORY ${WORK}/libraries
                RESULT_VARIABLE rc)
set(lib ${WORK}/libraries/lazo)
set(ino ${lib}/examples/${SKETCH}/${SKETCH}.ino)
if(NOT rc EQUAL 0 OR NOT EXISTS ${lib}/library.properties OR NOT EXISTS ${ino})
  message(FATAL_ERROR "${ZIP} does not hold lazo/library.properties and "
                      "lazo/examples/${SKETCH}/${SKETCH}.ino")
endif()

set(prefs "${ARDUINO_BUILDER_PREFS}")
execute_process(
  COMMAND ${ARDUINO_BUILDER} -compile -hardware ${HARDWARE} -hardware ${BUILDER_DIR}
          -tools ${BUILDER_DIR} -fqbn ${FQBN} -libraries ${WORK}/libraries
          -build-path ${WORK}/build -warnings all -verbose -prefs=${prefs} ${ino}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
file(WRITE ${WORK}/arduino-builder.log "${out}")
if(NOT rc EQUAL 0)
  # The messages without the (long) command lines, which stay in the log.
  string(REGEX REPLACE "\"/[^\n]*\n" "" messages "${out}")
  set(hint "")
  if(out MATCHES "[Cc]\\+\\+14|not a return-statement|only available with")
    string(CONCAT hint "\nThe Arduino toolchain compiles C++ as -std=gnu++11 (Debian's and "
           "upstream's AVR core alike), and the IDE has no per-library setting to change it: the "
           "core and the HAL must not use C++14-only features (relaxed constexpr, variable "
           "templates, generic lambdas, aggregates with member initializers...).")
  endif()
  message(FATAL_ERROR "arduino-builder failed (${rc}) on ${SKETCH}.ino for ${FQBN} "
                      "(full log: ${WORK}/arduino-builder.log):\n${messages}${hint}")
endif()

# Every source under the library's src/ compiled, subfolders included (1.5-format library).
file(GLOB_RECURSE sources RELATIVE ${lib}/src ${lib}/src/*.cpp ${lib}/src/*.c)
set(uncompiled "")
foreach(s IN LISTS sources)
  if(NOT EXISTS ${WORK}/build/libraries/lazo/${s}.o)
    list(APPEND uncompiled ${s})
  endif()
endforeach()
if(NOT sources OR uncompiled)
  message(FATAL_ERROR "library sources not compiled by arduino-builder: ${uncompiled}")
endif()

# No warning from lazo's sources or the sketch (the Arduino core's own are not ours).
string(REGEX MATCHALL "[^\n]*(libraries/lazo/|${SKETCH}\\.ino)[^\n]*warning:[^\n]*" warnings
       "${out}")
if(warnings)
  string(REPLACE ";" "\n" warnings "${warnings}")
  message(FATAL_ERROR "compiler warnings in lazo's sources:\n${warnings}")
endif()

# The image carries its descriptor (marker "lazo-img"): lazo's host tools read its record.
set(elf ${WORK}/build/${SKETCH}.ino.elf)
execute_process(COMMAND ${AVR_OBJCOPY} -O binary -R .eeprom ${elf} ${WORK}/image.bin
                RESULT_VARIABLE rc)
file(READ ${WORK}/image.bin image HEX)
string(FIND "${image}" "6c617a6f2d696d67" marker)
if(NOT rc EQUAL 0 OR marker LESS 0)
  message(FATAL_ERROR "${elf}: no image descriptor (marker lazo-img) in the flash image")
endif()

# The footprint, as the IDE reports it, and avr-size's view.
if(NOT out MATCHES "Sketch uses ([0-9]+) bytes [^\n]*Maximum is ([0-9]+) bytes")
  message(FATAL_ERROR "no \"Sketch uses\" line in arduino-builder's output:\n${out}")
endif()
set(flash ${CMAKE_MATCH_1})
set(flash_max ${CMAKE_MATCH_2})
if(NOT out MATCHES "Global variables use ([0-9]+) bytes [^\n]*Maximum is ([0-9]+) bytes")
  message(FATAL_ERROR "no \"Global variables use\" line in arduino-builder's output:\n${out}")
endif()
set(ram ${CMAKE_MATCH_1})
set(ram_max ${CMAKE_MATCH_2})
execute_process(COMMAND ${AVR_SIZE} -C --mcu=atmega328p ${elf} OUTPUT_VARIABLE size_out)
math(EXPR ram_left "${ram_max} - ${ram}")
string(CONCAT report "${SKETCH}.ino for ${FQBN} (arduino-builder, Debian arduino-core-avr): "
       "flash ${flash} of ${flash_max} bytes, RAM ${ram} of ${ram_max} bytes (${ram_left} left "
       "for the stack)")
file(WRITE ${WORK}/footprint.txt "${report}\n${size_out}")
message(STATUS "${report}\n${size_out}")
math(EXPR ram_limit "${ram_max} * 3 / 4")
if(ram GREATER_EQUAL ram_limit)
  message(FATAL_ERROR "RAM ${ram} bytes: at or above the IDE's low-memory threshold ${ram_limit}")
endif()
