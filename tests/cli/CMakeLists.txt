# Every command on bad input (table-driven): exit code, one line on stderr, nothing written.
add_executable(cli_bad_input_tests bad_input_test.cpp)
target_link_libraries(cli_bad_input_tests PRIVATE GTest::gtest_main)
target_compile_definitions(cli_bad_input_tests PRIVATE LAZO_EXE="$<TARGET_FILE:lazo>")
add_dependencies(cli_bad_input_tests lazo)
gtest_discover_tests(cli_bad_input_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli TIMEOUT 600)
