# cmake -DSOURCE_DIR=<repo> -DOUT_DIR=<dir> [-DURL=<url>] -P arduino_library.cmake
# Assembles the Arduino library OUT_DIR/lazo/ from the repository's sources and zips it to
# OUT_DIR/lazo.zip ("Sketch > Include Library > Add .ZIP Library"). Nothing is edited on the way:
#   lazo/library.properties                 arduino/library.properties.in, version from the core
#   lazo/src/lazo.h                         arduino/src/lazo.h (the header a sketch includes)
#   lazo/src/firmware/core/                 firmware/core/*, as it is
#   lazo/src/hal/hal.hpp                    hal/hal.hpp
#   lazo/src/hal/hal_platform.hpp           hal/avr/hal_platform.hpp (the Arduino core's boards are
#                                           AVRs too), beside hal.hpp, where its
#                                           #include "hal_platform.hpp" finds it
#   lazo/src/hal/avr/reset_cause.hpp        hal/avr/reset_cause.hpp, shared with the bare-metal HAL
#   lazo/src/hal/arduino/hal_arduino.cpp    hal/arduino/hal_arduino.cpp
#   lazo/examples/                          arduino/examples/*
#   lazo/LICENSE                            LICENSE
# The IDE puts lazo/src on the include path (a 1.5-format library: library.properties and src/),
# so the core's "firmware/core/..." and "hal/hal.hpp" includes resolve as in the repository, and it
# compiles every .cpp under src/, subfolders included.
foreach(var SOURCE_DIR OUT_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "arduino_library.cmake: -D${var}=... is required")
  endif()
endforeach()

# The library's version is the firmware's (firmware/core/image_descriptor.hpp).
file(STRINGS ${SOURCE_DIR}/firmware/core/image_descriptor.hpp version_lines
     REGEX "kFirmwareVersion(Major|Minor) = [0-9]+;")
set(major "")
set(minor "")
foreach(line IN LISTS version_lines)
  if(line MATCHES "kFirmwareVersionMajor = ([0-9]+);")
    set(major ${CMAKE_MATCH_1})
  elseif(line MATCHES "kFirmwareVersionMinor = ([0-9]+);")
    set(minor ${CMAKE_MATCH_1})
  endif()
endforeach()
if(major STREQUAL "" OR minor STREQUAL "")
  message(FATAL_ERROR "no kFirmwareVersionMajor/Minor in firmware/core/image_descriptor.hpp")
endif()
set(LAZO_ARDUINO_VERSION ${major}.${minor}.0)
set(LAZO_ARDUINO_URL "${URL}")

set(lib ${OUT_DIR}/lazo)
file(REMOVE_RECURSE ${lib})
file(REMOVE ${OUT_DIR}/lazo.zip)
file(MAKE_DIRECTORY ${lib}/src/hal/arduino ${lib}/src/hal/avr)
configure_file(${SOURCE_DIR}/arduino/library.properties.in ${lib}/library.properties @ONLY)
file(COPY ${SOURCE_DIR}/arduino/src/lazo.h DESTINATION ${lib}/src)
file(COPY ${SOURCE_DIR}/firmware/core DESTINATION ${lib}/src/firmware
     FILES_MATCHING PATTERN "*.hpp" PATTERN "*.cpp" PATTERN "*.h")
file(COPY ${SOURCE_DIR}/hal/hal.hpp ${SOURCE_DIR}/hal/avr/hal_platform.hpp
     DESTINATION ${lib}/src/hal)
file(COPY ${SOURCE_DIR}/hal/avr/reset_cause.hpp DESTINATION ${lib}/src/hal/avr)
file(COPY ${SOURCE_DIR}/hal/arduino/hal_arduino.cpp DESTINATION ${lib}/src/hal/arduino)
file(COPY ${SOURCE_DIR}/arduino/examples DESTINATION ${lib})
file(COPY ${SOURCE_DIR}/LICENSE DESTINATION ${lib})

# One top folder, lazo/, as the IDE's Add .ZIP Library expects; fixed file times.
execute_process(COMMAND ${CMAKE_COMMAND} -E tar cf lazo.zip --format=zip --mtime=1980-01-02 lazo
                WORKING_DIRECTORY ${OUT_DIR} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "could not write ${OUT_DIR}/lazo.zip")
endif()
file(GLOB_RECURSE members ${lib}/*)
list(LENGTH members count)
message(STATUS "Arduino library lazo ${LAZO_ARDUINO_VERSION}: ${lib} (${count} files), "
               "${OUT_DIR}/lazo.zip")
