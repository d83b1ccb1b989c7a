add_executable(lazo main.cpp ${PROJECT_SOURCE_DIR}/host/sim/sim_command.cpp
               ${PROJECT_SOURCE_DIR}/host/hil/hil_command.cpp)
target_link_libraries(lazo PRIVATE lazo_sim lazo_hil lazo_cases lazo_identify lazo_design
                      lazo_board lazo_dashboard lazo_options CLI11::CLI11)
install(TARGETS lazo RUNTIME DESTINATION bin)
