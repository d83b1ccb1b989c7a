# The seed-000 case studies (RLC, DC motor) and their commands.
lazo_test(cases_test rlc_test.cpp rlc_identify_test.cpp motor_test.cpp LIBS lazo_cases)

# The commands end to end on their own synthetic logs (the seed's data files are absent).
add_test(NAME cases_cli_rlc_identify
         COMMAND ${CMAKE_COMMAND} -DLAZO=$<TARGET_FILE:lazo> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_round_trip.cmake)
set_tests_properties(cases_cli_rlc_identify PROPERTIES LABELS cli)
