# State feedback at the physical limit: the bound, Riccati, the law, the experiment.
lazo_test(control_test time_optimal_test.cpp riccati_test.cpp state_feedback_test.cpp
          experiment_test.cpp state_feedback_design_test.cpp loop_margins_test.cpp LIBS lazo_control)
