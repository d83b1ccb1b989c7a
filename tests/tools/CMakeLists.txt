# Board constants only from firmware/core/board.hpp: tools/check_board_literals.py scans host/
# (comments and strings skipped) and names each literal with the constant to use instead.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME board_literals
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/check_board_literals.py
                 ${PROJECT_SOURCE_DIR} host)
# The scan fails on literals planted in a fixture (six of them; comments, strings, a buffer's
# size and a fraction 0.1 are not counted): it can fail.
add_test(NAME board_literals_catches_planted
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/check_board_literals.py
                 ${PROJECT_SOURCE_DIR} tests/tools/board_literals)
set_tests_properties(board_literals_catches_planted PROPERTIES
                     PASS_REGULAR_EXPRESSION "\n6 board literal\\(s\\) outside")
set_tests_properties(board_literals board_literals_catches_planted PROPERTIES LABELS unit)
