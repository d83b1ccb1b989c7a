# Board workflow tests: the serial port, the recorder, the replay and the commands, all
# without hardware (a pty from the test or `lazo hil --pty` is the board, a script is avrdude).
# Every test here also carries the label board (ctest -L board).
set_property(DIRECTORY PROPERTY LABELS board)
lazo_test(board_test board_test.cpp LIBS lazo_board)

# flash, monitor, compare, tune, doctor, step-test and the dashboard's port as a bench user runs
# them, on one pty harness (board_command_support.hpp; needs the lazo binary and the firmware
# .hex): a test file and a binary per command.
foreach(command flash monitor compare tune doctor step_test dashboard)
  set(test board_${command}_command_test)
  lazo_test(${test} ${command}_command_test.cpp LIBS nlohmann_json::nlohmann_json lazo_telemetry
            lazo_board)
  target_compile_definitions(${test} PRIVATE LAZO_BINARY="$<TARGET_FILE:lazo>"
                                             LAZO_FIRMWARE_HEX="${LAZO_FIRMWARE_HEX}")
  add_dependencies(${test} lazo firmware_avr)
endforeach()

# `lazo tune`'s commands and checks for a request, without a board.
lazo_test(board_tune_test tune_test.cpp LIBS lazo_board)

# `lazo doctor`'s judgements on synthetic pulses (closed-form ladder responses).
lazo_test(board_doctor_test doctor_test.cpp LIBS lazo_board)

# The controller a recording names (its header comments) and what compare simulates from them.
lazo_test(board_recorded_controller_test recorded_controller_test.cpp LIBS lazo_board)

# `lazo step-test`'s stillness rule on closed-form holds.
lazo_test(board_step_test_test step_test_test.cpp LIBS lazo_board)
