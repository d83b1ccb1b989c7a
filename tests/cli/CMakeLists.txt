# Every command on bad input (table-driven): exit code, one line on stderr, nothing written.
add_executable(cli_bad_input_tests bad_input_test.cpp)
target_link_libraries(cli_bad_input_tests PRIVATE GTest::gtest)  # its own main()
target_compile_definitions(cli_bad_input_tests PRIVATE LAZO_EXE="$<TARGET_FILE:lazo>")
add_dependencies(cli_bad_input_tests lazo)
gtest_discover_tests(cli_bad_input_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli TIMEOUT 600)

# Every command's --help: within 100 columns, plain words, the controller kinds of the table.
lazo_test(cli_help_tests help_test.cpp LIBS lazo_record nlohmann_json::nlohmann_json)
target_compile_definitions(cli_help_tests PRIVATE LAZO_BINARY="$<TARGET_FILE:lazo>")
add_dependencies(cli_help_tests lazo)
