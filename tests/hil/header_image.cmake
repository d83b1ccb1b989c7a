# cmake -DLAZO=... -DTESTER=... -DROOT=... -DWORK=... -P header_image.cmake
# Builds the firmware with a header of `lazo design --gain 2.4 --emit-header` (the AVR tree as a
# user configures it) and runs header_image_test against that image. Fails on any step.
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(header "${WORK}/k24.hpp")
execute_process(COMMAND "${LAZO}" design --gain 2.4 --emit-header "${header}" RESULT_VARIABLE rc
                OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS "${header}")
  message(FATAL_ERROR "lazo design --gain 2.4 --emit-header failed (${rc}): ${err}")
endif()
execute_process(COMMAND "${CMAKE_COMMAND}" -S "${ROOT}" -B "${WORK}/avr"
                        "-DCMAKE_TOOLCHAIN_FILE=${ROOT}/cmake/avr-gcc.cmake"
                        -DCMAKE_BUILD_TYPE=MinSizeRel "-DLAZO_CONTROLLER_HEADER=${header}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the firmware with ${header} failed:\n${out}\n${err}")
endif()
execute_process(COMMAND "${CMAKE_COMMAND}" --build "${WORK}/avr" --target lazo.elf
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(hex "${WORK}/avr/firmware/lazo.hex")
if(NOT rc EQUAL 0 OR NOT EXISTS "${hex}")
  message(FATAL_ERROR "building the firmware with ${header} failed:\n${out}\n${err}")
endif()
execute_process(COMMAND "${CMAKE_COMMAND}" -E env "LAZO_TEST_FIRMWARE=${hex}" "${TESTER}"
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "header_image_test failed against ${hex}")
endif()
