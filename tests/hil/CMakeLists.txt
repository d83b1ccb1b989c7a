# HIL tests: the production .hex in simavr. They need the AVR build (firmware_avr).
add_executable(hil_tests hil_test.cpp)
target_link_libraries(hil_tests PRIVATE lazo_hil lazo_sim GTest::gtest_main)
add_dependencies(hil_tests firmware_avr)
gtest_discover_tests(hil_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS hil)

# The bench link: commands through the harness, and the host commands through `lazo hil --pty`.
add_executable(bench_link_tests bench_link_test.cpp)
target_link_libraries(bench_link_tests PRIVATE lazo_board lazo_hil lazo_sim lazo_record
                      GTest::gtest_main)
target_compile_definitions(bench_link_tests PRIVATE LAZO_BINARY="$<TARGET_FILE:lazo>")
add_dependencies(bench_link_tests firmware_avr lazo)
gtest_discover_tests(bench_link_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS hil)
