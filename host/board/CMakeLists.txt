# The board workflow, `lazo flash`, `lazo monitor` and `lazo compare` (serial port,
# recorder, replay of a logged reference through the simulation).
add_library(lazo_board STATIC serial_port.cpp monitor.cpp flash.cpp compare.cpp
                              command_options.cpp flash_command.cpp monitor_command.cpp
                              compare_command.cpp bench_link.cpp tune.cpp tune_command.cpp
                              step_test.cpp step_test_command.cpp first_line.cpp
                              doctor.cpp doctor_analysis.cpp doctor_command.cpp
                              recorded_controller.cpp)
target_include_directories(lazo_board PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lazo_board PUBLIC lazo_sim lazo_hil lazo_telemetry lazo_identify lazo_plot lazo_core
                      lazo_options CLI11::CLI11
                      nlohmann_json::nlohmann_json)
target_compile_definitions(lazo_board PRIVATE LAZO_BUILD_DIR="${PROJECT_BINARY_DIR}")
# Its volts() is doctor.cpp's: compiled alone in the unity build (host/CMakeLists.txt).
set_source_files_properties(step_test.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
