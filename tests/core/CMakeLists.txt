# The control core as the firmware runs it: the difference equation, the scheduler, the
# reference, the telemetry and command lines, the state feedback (against lazo_control's design
# and its record) and the supervisor (against lazo_sim's plant).
lazo_test(core_tests difference_equation_test.cpp scheduler_test.cpp reference_test.cpp
          telemetry_test.cpp command_parser_test.cpp state_feedback_test.cpp supervisor_test.cpp
          LIBS lazo_core lazo_hal_host lazo_control lazo_record lazo_sim)
