# State feedback at the physical limit: time-optimal bound (GLPK), Riccati solvers,
# the observer-based state-feedback law in the firmware's split form, its closed-loop evaluation
# on the lab's experiment and its (robust) design.
find_library(GLPK_LIBRARY glpk REQUIRED)
find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
add_library(lazo_control STATIC time_optimal.cpp riccati.cpp state_feedback.cpp experiment.cpp
            state_feedback_design.cpp loop_margins.cpp)
target_include_directories(lazo_control PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${GLPK_INCLUDE_DIR})
target_link_libraries(lazo_control PUBLIC lazo_lti lazo_plant lazo_analysis lazo_hal_host
                      PRIVATE ${GLPK_LIBRARY})
