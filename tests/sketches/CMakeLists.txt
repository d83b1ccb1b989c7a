# Sketches as students write them, built by arduino-builder for the UNO (Debian's
# arduino-core-avr), for the simulated bench (`lazo hil --firmware`): the seed's Listing 1 (with
# the TaskScheduler stand-in of libraries/), one timed by delay(100), one scheduled on millis().
# Each build is a test (label arduino) and the fixture of the tests that grade its image:
#   build/tests/sketches/<name>/<name>.ino.hex and .elf
foreach(name seed_listing1 delay_loop millis_loop)
  add_test(NAME sketch_${name}_builds
           COMMAND ${CMAKE_COMMAND} -DSKETCH_DIR=${CMAKE_CURRENT_SOURCE_DIR}/${name}
                   -DLIBRARIES=${CMAKE_CURRENT_SOURCE_DIR}/libraries
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/${name}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/build_sketch.cmake)
  set_tests_properties(sketch_${name}_builds PROPERTIES LABELS arduino TIMEOUT 600
                       FIXTURES_SETUP sketch_${name})
endforeach()
