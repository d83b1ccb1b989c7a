# HIL tests: the production .hex in simavr. They need the AVR build (firmware_avr).
add_executable(hil_tests hil_test.cpp)
target_link_libraries(hil_tests PRIVATE lazo_hil lazo_sim GTest::gtest_main)
add_dependencies(hil_tests firmware_avr)
gtest_discover_tests(hil_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS hil)

# The controllers on the real .hex against their bounds, their double models and the predictions.
add_executable(hil_controller_tests state_feedback_test.cpp prediction_test.cpp)
target_link_libraries(hil_controller_tests PRIVATE lazo_hil lazo_sim GTest::gtest_main)
add_dependencies(hil_controller_tests firmware_avr)
gtest_discover_tests(hil_controller_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS hil)

# The commands as a user runs them with a designed controller (needs the lazo binary).
add_executable(hil_command_tests command_test.cpp)
target_link_libraries(hil_command_tests PRIVATE lazo_telemetry nlohmann_json::nlohmann_json
                      GTest::gtest_main)
target_compile_definitions(hil_command_tests PRIVATE LAZO_BINARY="$<TARGET_FILE:lazo>")
add_dependencies(hil_command_tests lazo firmware_avr)
gtest_discover_tests(hil_command_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS hil)

# The firmware built with a K = 2.4 header (an extra AVR build at test time), against its
# host-native run and its reports.
add_executable(header_image_test header_image_test.cpp)
target_link_libraries(header_image_test PRIVATE lazo_hil lazo_sim GTest::gtest_main)
target_compile_definitions(header_image_test PRIVATE LAZO_BINARY="$<TARGET_FILE:lazo>")
add_dependencies(header_image_test lazo)
add_test(NAME hil_header_image
         COMMAND ${CMAKE_COMMAND} -DLAZO=$<TARGET_FILE:lazo> -DTESTER=$<TARGET_FILE:header_image_test>
                 -DROOT=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/header_image
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/header_image.cmake)
set_tests_properties(hil_header_image PROPERTIES LABELS hil)
