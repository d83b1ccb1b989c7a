# The host-native run, its scenarios and disturbances (host/sim, host/plant/disturbances).
lazo_test(host_sim_tests host_run_test.cpp scenario_test.cpp disturbance_test.cpp LIBS lazo_sim)

# `lazo sim` and `lazo hil` on bad input: a non-zero exit AND the message that names the problem.
function(lazo_run_bad_input name regex)
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DLAZO=$<TARGET_FILE:lazo> "-DREGEX=${regex}"
                   "-DARGS=${ARGN}" -P ${PROJECT_SOURCE_DIR}/cmake/expect_failure.cmake)
  set_tests_properties(${name} PROPERTIES LABELS cli)
endfunction()
lazo_run_bad_input(sim_cli_negative_component "--r1: '-5' is outside 1..1e\\+08 Ohm"
                   sim --r1 -5 --no-plot)
lazo_run_bad_input(sim_cli_zero_capacitor "--c2: '0' is outside 1e-12..10 F" sim --c2 0 --no-plot)
lazo_run_bad_input(sim_cli_malformed_profile "--pot: 'a:1' is not t:value with numbers"
                   sim --pot a:1 --no-plot)
lazo_run_bad_input(sim_cli_unknown_option "--bogus" sim --bogus)
lazo_run_bad_input(sim_cli_bad_duration "--duration: '-1' is outside 0.1..86400 s"
                   sim --duration -1 --no-plot)
lazo_run_bad_input(hil_cli_missing_firmware "--firmware: /nonexistent/lazo.hex: No such file"
                   hil --firmware /nonexistent/lazo.hex --no-plot)
