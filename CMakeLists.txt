cmake_minimum_required(VERSION 3.25)
project(lazo VERSION 0.1 LANGUAGES C CXX)

# One source tree, two build trees: this one for the ATmega328P when configured with
# cmake/avr-gcc.cmake, otherwise the host tree, which also builds the AVR tree as a sub-build so
# that the HIL tests always have the current .hex.
if(CMAKE_SYSTEM_PROCESSOR STREQUAL "avr")
  set(CMAKE_CXX_STANDARD 14)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS ON)
  add_subdirectory(firmware)
  return()
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)

set(LAZO_CONTROLLER_HEADER "" CACHE FILEPATH
    "Header from `lazo design --emit-header`, passed on to the firmware build (optional)")
set(AVRDUDE_PORT /dev/ttyACM0 CACHE STRING "Serial port of the UNO for the `flash` target")
include(ExternalProject)
ExternalProject_Add(firmware_avr
  SOURCE_DIR ${PROJECT_SOURCE_DIR}
  BINARY_DIR ${PROJECT_BINARY_DIR}/avr
  CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${PROJECT_SOURCE_DIR}/cmake/avr-gcc.cmake
             -DCMAKE_BUILD_TYPE=MinSizeRel
             -DLAZO_CONTROLLER_HEADER=${LAZO_CONTROLLER_HEADER}
             -DAVRDUDE_PORT=${AVRDUDE_PORT}
             # ccache (or tools/time-compile.sh) for the AVR tree too
             -DCMAKE_C_COMPILER_LAUNCHER=${CMAKE_C_COMPILER_LAUNCHER}
             -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
             -DCMAKE_CXX_LINKER_LAUNCHER=${CMAKE_CXX_LINKER_LAUNCHER}
  BUILD_ALWAYS ON
  INSTALL_COMMAND ""
  USES_TERMINAL_BUILD ON)
# `cmake --build build --target flash`: upload lazo.hex with avrdude (the AVR tree's target).
add_custom_target(flash
  COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR}/avr --target flash
  DEPENDS firmware_avr
  USES_TERMINAL)
set(LAZO_FIRMWARE_DIR ${PROJECT_BINARY_DIR}/avr/firmware)
set(LAZO_FIRMWARE_HEX ${LAZO_FIRMWARE_DIR}/lazo.hex)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SIMAVR REQUIRED IMPORTED_TARGET simavr)
find_library(LIBELF elf REQUIRED)

# The portable control core, compiled by the host compiler exactly as the firmware uses it.
add_library(lazo_core STATIC firmware/core/application.cpp firmware/core/command.cpp
            firmware/core/names.cpp firmware/core/settings_store.cpp firmware/core/state_feedback.cpp
            firmware/core/supervisor.cpp
            firmware/core/telemetry.cpp
            firmware/core/text_format.cpp)
# hal/host/hal_platform.hpp is the host's platform header of hal/hal.hpp (modm-style).
target_include_directories(lazo_core PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/hal/host)
if(LAZO_CONTROLLER_HEADER)
  # The same default record as the image built beside it.
  target_compile_definitions(lazo_core PUBLIC LAZO_CONTROLLER_HEADER="${LAZO_CONTROLLER_HEADER}")
endif()
# C++14 like the firmware (avr-gcc 5.4), so that the host catches what the AVR build would refuse.
set_target_properties(lazo_core PROPERTIES CXX_STANDARD 14 CXX_EXTENSIONS OFF)

# The core must stay portable: no AVR header, no HAL implementation.
add_custom_target(core_portability ALL
  COMMAND ${CMAKE_COMMAND} -DDIR=${PROJECT_SOURCE_DIR}/firmware/core
          -P ${PROJECT_SOURCE_DIR}/cmake/check_core_portable.cmake
  COMMENT "Checking that firmware/core includes no AVR header or HAL implementation")

add_subdirectory(host)
add_subdirectory(hal/host)

# `cmake --install build [--prefix DIR]`: bin/lazo, with its plot script and firmware images in
# share/lazo (found from the program's own path, see host/paths).
install(FILES tools/lazo_plot.py DESTINATION share/lazo/tools)
install(DIRECTORY ${LAZO_FIRMWARE_DIR}/ DESTINATION share/lazo/firmware
        FILES_MATCHING PATTERN "*.hex" PATTERN "*.elf" PATTERN "CMakeFiles" EXCLUDE)
# The core as an Arduino library (build/arduino/lazo.zip), with the Arduino HAL (hal/arduino).
add_subdirectory(arduino)

# The tests and benchmarks (tools/setup.sh --main configures a fresh tree without them, for the
# main job alone: the lazo program and the images).
include(CTest)
option(LAZO_BENCHMARKS "Build the benchmarks (Google Benchmark)" ${BUILD_TESTING})
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(LAZO_BENCHMARKS)
  add_subdirectory(bench)
endif()
