# The seed-000 case studies (series RLC, DC motor), their Euler/exact engines and the
# `lazo rlc` and `lazo motor` commands.
add_library(lazo_cases STATIC euler.cpp rlc.cpp dc_motor.cpp motor_cases.cpp rlc_command.cpp
                              motor_command.cpp)
target_include_directories(lazo_cases PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lazo_cases PUBLIC lazo_options lazo_identify lazo_lti lazo_analysis lazo_telemetry
                      lazo_plot lazo_record CLI11::CLI11 nlohmann_json::nlohmann_json)
