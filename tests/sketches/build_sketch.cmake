# cmake -DSKETCH_DIR=<folder with NAME.ino> -DLIBRARIES=<sketchbook libraries> -DWORK=<build dir>
#       [-DHARDWARE=<dir>] [-DBUILDER_DIR=<dir>] [-DFQBN=arduino:avr:uno] -P build_sketch.cmake
# Builds a sketch for the UNO with arduino-builder from Debian's arduino-core-avr, as the Arduino
# IDE does ("Export compiled binary": WORK/NAME.ino.hex and .elf), with the DECIMAL_DIG
# workaround that Debian 12's core needs. Fails, never skips, without arduino-builder or the core.
include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/arduino_builder.cmake)
get_filename_component(name ${SKETCH_DIR} NAME)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
execute_process(
  COMMAND ${ARDUINO_BUILDER} -compile -hardware ${HARDWARE} -hardware ${BUILDER_DIR}
          -tools ${BUILDER_DIR} -fqbn ${FQBN} -libraries ${LIBRARIES} -build-path ${WORK}
          -warnings default "-prefs=${ARDUINO_BUILDER_PREFS}"
          ${SKETCH_DIR}/${name}.ino
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
file(WRITE ${WORK}/arduino-builder.log "${out}")
if(NOT rc EQUAL 0 OR NOT EXISTS ${WORK}/${name}.ino.hex OR NOT EXISTS ${WORK}/${name}.ino.elf)
  string(REGEX REPLACE "\"/[^\n]*\n" "" messages "${out}")
  message(FATAL_ERROR "arduino-builder failed (${rc}) on ${name}.ino (full log: "
                      "${WORK}/arduino-builder.log):\n${messages}")
endif()
if(out MATCHES "Sketch uses ([0-9]+) bytes[^\n]*\n[^\n]*Global variables use ([0-9]+) bytes")
  message(STATUS "${name}: ${CMAKE_MATCH_1} B of flash, ${CMAKE_MATCH_2} B of RAM (the IDE's figures)")
endif()
