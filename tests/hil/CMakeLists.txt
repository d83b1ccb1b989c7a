# HIL tests: the production .hex in simavr. They need the AVR build (firmware_avr).
# One executable, label hil: the production .hex in simavr (hil_test.cpp, reply_budget_test.cpp);
# the controllers on the real .hex against their bounds, their double models and the predictions
# (state_feedback_test.cpp, prediction_test.cpp); the commands as a user runs them with a designed
# controller (hil_command_test.cpp, needs the lazo binary); the bench link: commands through the
# harness, and the host commands through `lazo hil --pty` (bench_link_test.cpp); faults in
# simavr: sensor faults, hangs, resets, garbage (fault_test.cpp, bootloader_test.cpp,
# firmware/core/supervisor.hpp); foreign images (tests/hil/foreign, built in the AVR tree)
# measured and graded as sketches (foreign_test.cpp).
add_executable(hil_tests hil_test.cpp reply_budget_test.cpp state_feedback_test.cpp
               prediction_test.cpp hil_command_test.cpp bench_link_test.cpp fault_test.cpp
               bootloader_test.cpp foreign_test.cpp)
target_link_libraries(hil_tests PRIVATE lazo_board lazo_hil lazo_sim lazo_design lazo_record
                      lazo_telemetry nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(hil_tests PRIVATE LAZO_BINARY="$<TARGET_FILE:lazo>"
                           LAZO_FOREIGN_DIR="${PROJECT_BINARY_DIR}/avr/foreign")
add_dependencies(hil_tests firmware_avr lazo)
gtest_discover_tests(hil_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS hil TIMEOUT 600)

# The firmware built with a K = 2.4 header (an extra AVR build at test time), against its
# host-native run and its reports.
add_executable(header_image_test header_image_test.cpp)
target_link_libraries(header_image_test PRIVATE lazo_board lazo_hil lazo_sim GTest::gtest_main)
target_compile_definitions(header_image_test PRIVATE LAZO_BINARY="$<TARGET_FILE:lazo>")
add_dependencies(header_image_test lazo)
add_test(NAME hil_header_image
         COMMAND ${CMAKE_COMMAND} -DLAZO=$<TARGET_FILE:lazo> -DTESTER=$<TARGET_FILE:header_image_test>
                 -DROOT=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/header_image
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/header_image.cmake)
set_tests_properties(hil_header_image PROPERTIES LABELS hil)

# Bad input to the bench link's commands: one line on stderr, exit 1 (usage errors 2).
function(lazo_bench_link_refuses name regex)
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DLAZO=$<TARGET_FILE:lazo> "-DREGEX=${regex}"
                   "-DARGS=${ARGN}" -P ${PROJECT_SOURCE_DIR}/cmake/expect_failure.cmake)
  set_tests_properties(${name} PROPERTIES LABELS cli)
endfunction()
lazo_bench_link_refuses(tune_cli_missing_port "no port /nonexistent/uno" tune --port
                        /nonexistent/uno --gain 2)
lazo_bench_link_refuses(tune_cli_not_a_tty "is not a serial port|not a tty" tune --port
                        /etc/hostname --gain 2)
lazo_bench_link_refuses(step_test_cli_needs_from_and_to "--from is required" step-test --port
                        /nonexistent/uno --to 3)
lazo_bench_link_refuses(design_cli_plant_file_missing "--plant: /nonexistent/model.json" design --plant
                        /nonexistent/model.json)
lazo_bench_link_refuses(design_cli_plant_and_components "give one plant" design --plant
                        ${PROJECT_SOURCE_DIR}/docs/bench-link.md --r1 4700)
lazo_bench_link_refuses(hil_cli_pty_link_needs_pty "need --pty" hil --pty-link
                        ${CMAKE_CURRENT_BINARY_DIR}/no-such-link --duration 1)

# Arduino sketches graded (the students' of tests/sketches, the library's SeedExperiment).
add_executable(sketch_grade_tests sketch_grade_test.cpp spin_fast_forward_test.cpp)
target_link_libraries(sketch_grade_tests PRIVATE lazo_hil lazo_sim PkgConfig::SIMAVR GTest::gtest_main)
target_compile_definitions(sketch_grade_tests PRIVATE
  LAZO_SKETCHES_DIR="${PROJECT_BINARY_DIR}/tests/sketches"
  LAZO_SEED_EXPERIMENT_HEX="${PROJECT_BINARY_DIR}/tests/arduino/SeedExperiment/build/SeedExperiment.ino.hex"
  LAZO_FOREIGN_DIR="${PROJECT_BINARY_DIR}/avr/foreign"
  LAZO_BINARY="$<TARGET_FILE:lazo>")
target_include_directories(sketch_grade_tests PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(sketch_grade_tests firmware_avr lazo)
# One ctest test each (gtest_discover_tests splits list-valued properties): labels arduino and hil,
# the arduino-builder builds as fixtures.
foreach(t Sketches.ADelay100LoopDriftsByItsLoopsOwnWork Sketches.AMillisScheduledLoopStaysOnTheGrid
          Sketches.SeedExperimentGradesTheSameAsALazoImageAndAsAForeignOne
          SketchCommand.ExitZeroWhenEverySpecIsMetOneWhenOneIsNotTwoForUsage
          SketchCommand.VersusPutsTwoImagesSideBySide
          SketchCommand.APtyRunsAForeignImageAndGradesIt
          FastForward.AMillisScheduledSketchRunsTheSameToTheCycle
          FastForward.ADelaySketchRunsTheSameToTheCycle
          FastForward.TheSeedsSketchRunsTheSameToTheCycle
          FastForward.TheLazoImageRunsTheSameToTheCycle
          PhaseCorrectTimers.OverflowAtTheDatasheetsRate)
  add_test(NAME ${t} COMMAND sketch_grade_tests --gtest_filter=${t})
  # A filter that selects nothing (a renamed test, a stale binary) passes in GoogleTest: ask
  # for the one test passed.
  set_tests_properties(${t} PROPERTIES LABELS "arduino;hil" TIMEOUT 600
                       FIXTURES_REQUIRED
                       "arduino_sketch;sketch_seed_listing1;sketch_delay_loop;sketch_millis_loop"
                       PASS_REGULAR_EXPRESSION "\\[  PASSED  \\] 1 test\\.")
endforeach()
