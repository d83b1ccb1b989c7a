# Design tests: the seed's numbers, closed forms, the firmware header, the commands.
# The seed's numbers, closed forms and the firmware header (design_test.cpp,
# controller_header_test.cpp); the commands as a user runs them (design_command_test.cpp), and
# `lazo model --time-optimal` and `lazo design --controller state-feedback`
# (state_feedback_command_test.cpp), which need the lazo binary.
lazo_test(design_tests design_test.cpp controller_header_test.cpp design_command_test.cpp
          state_feedback_command_test.cpp LIBS lazo_design lazo_core nlohmann_json::nlohmann_json)
target_compile_definitions(design_tests PRIVATE LAZO_BINARY="$<TARGET_FILE:lazo>")
add_dependencies(design_tests lazo firmware_avr)

# A header written by `lazo design --emit-header` must compile in place of the firmware's default
# constants, with the host compiler and with avr-gcc (the firmware's own flags and core).
find_program(LAZO_AVR_GXX avr-g++)
add_test(NAME design_emitted_header_compiles
         COMMAND ${CMAKE_COMMAND} -DLAZO=$<TARGET_FILE:lazo> -DCXX=${CMAKE_CXX_COMPILER}
                 -DAVR_CXX=${LAZO_AVR_GXX} -DROOT=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/emitted_header
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/emitted_header_compiles.cmake)
set_tests_properties(design_emitted_header_compiles PROPERTIES LABELS unit)
