# HIL tests: the production .hex in simavr. They need the AVR build (firmware_avr).
add_executable(hil_tests hil_test.cpp)
target_link_libraries(hil_tests PRIVATE lazo_hil lazo_sim GTest::gtest_main)
add_dependencies(hil_tests firmware_avr)
gtest_discover_tests(hil_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS hil)

# Faults in simavr: sensor faults, hangs, resets, garbage (firmware/core/supervisor.hpp).
add_executable(hil_fault_tests fault_test.cpp)
target_link_libraries(hil_fault_tests PRIVATE lazo_hil lazo_sim GTest::gtest_main)
add_dependencies(hil_fault_tests firmware_avr)
gtest_discover_tests(hil_fault_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS hil)
