lazo_test(host_sim_tests closed_loop_test.cpp telemetry_parser_test.cpp scenario_test.cpp
          LIBS lazo_sim)

# `lazo sim` and `lazo hil` on bad input: a non-zero exit AND the message that names the problem.
function(lazo_run_bad_input name regex)
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DLAZO=$<TARGET_FILE:lazo> "-DREGEX=${regex}"
                   "-DARGS=${ARGN}" -P ${PROJECT_SOURCE_DIR}/cmake/expect_failure.cmake)
  set_tests_properties(${name} PROPERTIES LABELS cli)
endfunction()
lazo_run_bad_input(sim_cli_negative_component "R1 must be positive and finite" sim --r1 -5 --no-plot)
lazo_run_bad_input(sim_cli_zero_capacitor "C2 must be positive and finite" sim --c2 0 --no-plot)
lazo_run_bad_input(sim_cli_malformed_profile "--pot: 'a:1' is not t:value with numbers"
                   sim --pot a:1 --no-plot)
lazo_run_bad_input(sim_cli_unknown_option "--bogus" sim --bogus)
lazo_run_bad_input(sim_cli_bad_duration "duration must be in" sim --duration -1 --no-plot)
lazo_run_bad_input(hil_cli_missing_firmware "missing or unreadable"
                   hil --firmware /nonexistent/lazo.hex --no-plot)
