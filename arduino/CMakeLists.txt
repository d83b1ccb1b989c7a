# The core as an Arduino library, assembled from the repository's sources (see
# cmake/arduino_library.cmake): build/arduino/lazo/ and build/arduino/lazo.zip, for the Arduino
# IDE's "Sketch > Include Library > Add .ZIP Library". `cmake --build build --target
# arduino-library`; also part of the default build (it only copies and zips: no compiler).
set(LAZO_ARDUINO_URL "" CACHE STRING "url= of the Arduino library's library.properties")

set(LAZO_ARDUINO_DIR ${PROJECT_BINARY_DIR}/arduino PARENT_SCOPE)
set(LAZO_ARDUINO_ZIP ${PROJECT_BINARY_DIR}/arduino/lazo.zip PARENT_SCOPE)
file(GLOB core_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/firmware/core/*)
file(GLOB_RECURSE example_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/examples/*)
add_custom_command(
  OUTPUT ${PROJECT_BINARY_DIR}/arduino/lazo.zip
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT_DIR=${PROJECT_BINARY_DIR}/arduino
          -DURL=${LAZO_ARDUINO_URL} -P ${PROJECT_SOURCE_DIR}/cmake/arduino_library.cmake
  DEPENDS ${core_files} ${example_files} ${PROJECT_SOURCE_DIR}/cmake/arduino_library.cmake
          ${PROJECT_SOURCE_DIR}/hal/hal.hpp ${PROJECT_SOURCE_DIR}/hal/avr/hal_platform.hpp
          ${PROJECT_SOURCE_DIR}/hal/avr/reset_cause.hpp
          ${PROJECT_SOURCE_DIR}/hal/arduino/hal_arduino.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/library.properties.in ${CMAKE_CURRENT_SOURCE_DIR}/src/lazo.h
          ${PROJECT_SOURCE_DIR}/LICENSE
  COMMENT "Arduino library: build/arduino/lazo/, build/arduino/lazo.zip"
  VERBATIM)
add_custom_target(arduino-library ALL DEPENDS ${PROJECT_BINARY_DIR}/arduino/lazo.zip)
