# The Arduino library's example compiled by arduino-builder for the UNO, from lazo.zip as the IDE
# installs it (Debian packages arduino-builder and arduino-core-avr; the test fails without
# them), then the image it makes run in simavr against the simulated plant.
set(work ${CMAKE_CURRENT_BINARY_DIR}/SeedExperiment)
add_test(NAME arduino_sketch_compiles
         COMMAND ${CMAKE_COMMAND} -DZIP=${LAZO_ARDUINO_ZIP} -DWORK=${work} -DSKETCH=SeedExperiment
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/compile_sketch.cmake)
set_tests_properties(arduino_sketch_compiles PROPERTIES LABELS arduino TIMEOUT 600
                     FIXTURES_SETUP arduino_sketch)
add_test(NAME arduino_sketch_hil
         COMMAND ${CMAKE_COMMAND} -DLAZO=$<TARGET_FILE:lazo>
                 -DHEX=${work}/build/SeedExperiment.ino.hex
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/SeedExperiment-hil
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/hil_sketch.cmake)
set_tests_properties(arduino_sketch_hil PROPERTIES LABELS "arduino;hil" TIMEOUT 300
                     FIXTURES_REQUIRED arduino_sketch)
# The README's arduino-builder block, run as it stands.
add_test(NAME arduino_readme_commands
         COMMAND ${CMAKE_COMMAND} -DREADME=${PROJECT_SOURCE_DIR}/README.md -DBUILD=${PROJECT_BINARY_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/readme-commands
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/readme_commands.cmake)
set_tests_properties(arduino_readme_commands PROPERTIES LABELS arduino TIMEOUT 600)
