# Board workflow tests: the serial port, the recorder, the replay and the commands, all
# without hardware (a pty from the test or `lazo hil --pty` is the board, a script is avrdude).
# Every test here also carries the label board (ctest -L board).
set_property(DIRECTORY PROPERTY LABELS board)
# The serial port, the recorder and the replay (board_test.cpp); flash, monitor, compare, tune,
# doctor, step-test and the dashboard's port as a bench user runs them, a file per command on one
# pty harness (flash_command_test.cpp, ..., board_command_support.hpp, board_test_support.hpp;
# needs the lazo binary and the firmware .hex); `lazo tune`'s commands and checks for a request,
# without a board (tune_test.cpp); `lazo doctor`'s judgements on synthetic pulses (closed-form
# ladder responses, doctor_test.cpp); the controller a recording names (its header comments) and
# what compare simulates from them (recorded_controller_test.cpp); `lazo step-test`'s stillness
# rule on closed-form holds (step_test_test.cpp).
lazo_test(board_tests board_test.cpp flash_command_test.cpp monitor_command_test.cpp
          compare_command_test.cpp tune_command_test.cpp doctor_command_test.cpp
          step_test_command_test.cpp dashboard_command_test.cpp tune_test.cpp doctor_test.cpp
          recorded_controller_test.cpp step_test_test.cpp
          LIBS nlohmann_json::nlohmann_json lazo_telemetry lazo_board)
target_compile_definitions(board_tests PRIVATE LAZO_BINARY="$<TARGET_FILE:lazo>"
                                               LAZO_FIRMWARE_HEX="${LAZO_FIRMWARE_HEX}")
add_dependencies(board_tests lazo firmware_avr)
