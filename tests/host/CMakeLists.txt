lazo_test(host_sim_tests closed_loop_test.cpp telemetry_parser_test.cpp scenario_test.cpp
          LIBS lazo_sim)
