lazo_test(core_tests difference_equation_test.cpp scheduler_test.cpp reference_test.cpp
          telemetry_test.cpp command_parser_test.cpp LIBS lazo_core lazo_hal_host)
lazo_test(state_feedback_tests state_feedback_test.cpp
          LIBS lazo_core lazo_hal_host lazo_control lazo_record)
lazo_test(supervisor_tests supervisor_test.cpp LIBS lazo_core lazo_hal_host lazo_sim)
