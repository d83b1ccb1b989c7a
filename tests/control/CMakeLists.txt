# State feedback at the physical limit: the bound, Riccati, the law, the experiment.
lazo_test(control_test time_optimal_test.cpp riccati_test.cpp state_feedback_test.cpp
          experiment_test.cpp state_feedback_design_test.cpp loop_margins_test.cpp LIBS lazo_control)

# The commands as a user runs them (needs the lazo binary).
lazo_test(control_command_test command_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(control_command_test PRIVATE LAZO_BINARY="$<TARGET_FILE:lazo>")
add_dependencies(control_command_test lazo)
