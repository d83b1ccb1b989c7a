# The dashboard's hub (edges, commands, CSV) without a browser, and `lazo dashboard` on
# bad options. The page itself is tested in a real browser: tests/browser.
pkg_check_modules(TEST_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
lazo_test(dashboard_tests session_test.cpp server_test.cpp LIBS lazo_dashboard
          PkgConfig::TEST_HTTPLIB)
add_dependencies(dashboard_tests firmware_avr)  # the sim link runs the .hex
target_compile_definitions(dashboard_tests PRIVATE
                           LAZO_FOREIGN_DIR="${PROJECT_BINARY_DIR}/avr/foreign")

function(lazo_dashboard_refuses name regex)
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DLAZO=$<TARGET_FILE:lazo> "-DREGEX=${regex}"
                   "-DARGS=${ARGN}" -P ${PROJECT_SOURCE_DIR}/cmake/expect_failure.cmake)
  set_tests_properties(${name} PROPERTIES LABELS cli)
endfunction()
lazo_dashboard_refuses(dashboard_cli_needs_a_board "give --sim or --port" dashboard)
lazo_dashboard_refuses(dashboard_cli_sim_or_port "excludes" dashboard --sim --port /dev/null)
lazo_dashboard_refuses(dashboard_cli_loopback_only "loopback address 127.0.0.1 only"
                       dashboard --sim --listen 0.0.0.0:8080)
lazo_dashboard_refuses(dashboard_cli_sim_option_on_port "--pot is for --sim"
                       dashboard --port /dev/ttyACM0 --pot 2.0)
lazo_dashboard_refuses(dashboard_cli_bad_plant "--r1: '-5' is outside 1..1e\\+08 Ohm"
                       dashboard --port /dev/ttyACM0 --r1 -5)
lazo_dashboard_refuses(dashboard_cli_missing_firmware "--firmware: /nonexistent/lazo.hex: No such"
                       dashboard --sim --firmware /nonexistent/lazo.hex)
