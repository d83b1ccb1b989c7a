lazo_test(host_sim_tests telemetry_parser_test.cpp scenario_test.cpp
          LIBS lazo_sim)
