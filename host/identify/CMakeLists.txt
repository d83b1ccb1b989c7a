# Chen's three-point identification, step logs, the RLC's physical parameters and the
# `lazo identify` command.
add_library(lazo_identify STATIC chen.cpp step_log.cpp rlc_parameters.cpp open_loop.cpp
            identify_command.cpp fit_json.cpp)
target_include_directories(lazo_identify PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lazo_identify PUBLIC lazo_options lazo_telemetry lazo_plant lazo_plot CLI11::CLI11
                      nlohmann_json::nlohmann_json)
