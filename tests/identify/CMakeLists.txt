# Chen identification, step logs, RLC parameters, RC ladder, and `lazo identify` on bad
# input.
lazo_test(identify_test chen_test.cpp step_log_test.cpp ladder_test.cpp open_loop_test.cpp LIBS
          lazo_identify lazo_plant lazo_sim)

# Command-level bad input: run the built `lazo` and require a non-zero exit AND the message
# (expect_failure.cmake checks both, so each test can fail either way).
function(lazo_identify_bad_input name regex)
  add_test(NAME identify_cli_${name}
           COMMAND ${CMAKE_COMMAND} -DLAZO=$<TARGET_FILE:lazo> "-DREGEX=${regex}"
                   "-DARGS=${ARGN}" -P ${PROJECT_SOURCE_DIR}/cmake/expect_failure.cmake)
  set_tests_properties(identify_cli_${name} PROPERTIES LABELS cli)
endfunction()
set(D ${CMAKE_CURRENT_SOURCE_DIR}/data)
lazo_identify_bad_input(missing_column "no column 'y' \\(the file has: t, u, v\\)"
                        identify --log ${D}/missing_column.csv)
lazo_identify_bad_input(non_monotonic "non_monotonic.csv:7: time column 't' does not increase"
                        identify --log ${D}/non_monotonic.csv)
lazo_identify_bad_input(no_step "no step in the input \\(it is constant at 1\\)"
                        identify --log ${D}/no_step.csv)
lazo_identify_bad_input(too_few "too few samples \\(5; at least 20"
                        identify --log ${D}/too_few.csv)
lazo_identify_bad_input(not_a_number "non_numeric.csv:4: column 'y' is not a number: 'abc'"
                        identify --log ${D}/non_numeric.csv)
lazo_identify_bad_input(missing_file "--log: .*does_not_exist.csv: No such file"
                        identify --log ${D}/does_not_exist.csv)
lazo_identify_bad_input(underdamped "Chen: .*b <= 0 \\(complex or repeated poles\\)"
                        identify --log ${D}/underdamped.csv)
lazo_identify_bad_input(bad_t1 "t1 = 0.05 s gives no valid estimate"
                        identify --log ${D}/underdamped.csv --t1 0.05)
lazo_identify_bad_input(motor_missing_column "no column 'ia'"
                        motor identify --log ${D}/missing_column.csv --va-column u --w-column v)

# Closed-loop telemetry refused, --force, an open-loop step accepted (the built `lazo`).
add_test(NAME identify_cli_open_loop_check
         COMMAND ${CMAKE_COMMAND} -DLAZO=$<TARGET_FILE:lazo> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/open_loop_cli.cmake)
set_tests_properties(identify_cli_open_loop_check PROPERTIES LABELS cli)
