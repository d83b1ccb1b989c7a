# Host libraries, one per folder, and the `lazo` command.

# Unity builds: a library's files compiled a few at a time as one translation unit, so that the
# headers they share (CLI11, nlohmann json, Eigen: seconds each per file) are compiled once per
# batch (docs/build.md: the cold build of `lazo` from 523 to 268 CPU s). Names in the anonymous
# namespaces of one library's files must differ; a file whose names collide with another's is
# compiled alone (SKIP_UNITY_BUILD_INCLUSION in its folder).
option(LAZO_UNITY_BUILD "Compile the host libraries as unity builds (docs/build.md)" ON)
set(CMAKE_UNITY_BUILD ${LAZO_UNITY_BUILD})
add_library(lazo_lti STATIC lti/state_space.cpp lti/polynomial.cpp lti/transfer_function.cpp
            lti/conversions.cpp lti/discretize.cpp lti/eigenvalues.cpp lti/frequency_response.cpp
            lti/root_locus.cpp
            lti/simulation.cpp)
target_include_directories(lazo_lti PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lazo_lti PUBLIC Eigen3::Eigen)

add_library(lazo_plant STATIC plant/rc_ladder.cpp plant/plant_file.cpp plant/disturbances.cpp)
target_link_libraries(lazo_plant PUBLIC lazo_lti PRIVATE lazo_io nlohmann_json::nlohmann_json)

add_library(lazo_analysis STATIC analysis/step_metrics.cpp analysis/edges.cpp)
target_include_directories(lazo_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lazo_analysis PUBLIC lazo_telemetry)

# Every output file is written through lazo_io (a secure temporary renamed into place).
add_library(lazo_io STATIC io/atomic_file.cpp io/stop_signal.cpp io/json_file.cpp)
target_include_directories(lazo_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lazo_io PUBLIC nlohmann_json::nlohmann_json)

# The option checks every command uses (host/cli/options.hpp).
add_library(lazo_options STATIC cli/options.cpp)
target_link_libraries(lazo_options PUBLIC lazo_io CLI11::CLI11)

add_library(lazo_telemetry STATIC telemetry/telemetry_parser.cpp telemetry/plotter_parser.cpp
            telemetry/csv.cpp)
target_include_directories(lazo_telemetry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lazo_telemetry PUBLIC lazo_core lazo_io)

# The controller record on the host: firmware images and their descriptors, JSON, EEPROM bytes.
add_library(lazo_record STATIC record/firmware_image.cpp record/record_json.cpp)
target_link_libraries(lazo_record PUBLIC lazo_core nlohmann_json::nlohmann_json PRIVATE lazo_io ${LIBELF})

add_library(lazo_sim STATIC sim/scenario.cpp sim/host_run.cpp sim/edge_report.cpp
            sim/telemetry_plot.cpp sim/run_outputs.cpp sim/prediction.cpp
            sim/disturbance_options.cpp)
target_link_libraries(lazo_sim PUBLIC lazo_hal_host lazo_plant lazo_analysis lazo_telemetry lazo_plot
                      lazo_record lazo_lti lazo_options CLI11::CLI11 nlohmann_json::nlohmann_json)

add_subdirectory(cli)

add_subdirectory(paths)
add_library(lazo_plot STATIC plot/plot.cpp)
target_include_directories(lazo_plot PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lazo_plot PUBLIC nlohmann_json::nlohmann_json lazo_io PRIVATE lazo_paths)
add_subdirectory(control)
add_subdirectory(design)

add_library(lazo_hil STATIC hil/simavr_board.cpp hil/uno_pins.cpp hil/elf_image.cpp hil/board_options.cpp hil/hil_timing.cpp hil/pty_bridge.cpp
            hil/bounded_edges.cpp hil/controller_table.cpp hil/sketch_grade.cpp
            hil/sketch_report.cpp hil/sketch_run.cpp hil/spin_fast_forward.cpp
            hil/phase_correct_timers.cpp)
target_link_libraries(lazo_hil PUBLIC lazo_sim lazo_plant lazo_hal_host lazo_telemetry lazo_control
                      lazo_io PRIVATE lazo_paths PkgConfig::SIMAVR ${LIBELF})
add_dependencies(lazo_hil firmware_avr)
add_subdirectory(cases)
add_subdirectory(identify)
add_subdirectory(board)
add_subdirectory(dashboard)

# The libraries that parse options, talk to a port, serve a page or write files, and those that
# design (PI, state feedback, identification, the motor and RLC cases), at -O2 rather than
# Release's -O3: 7-15 % less CPU to compile each (docs/build.md), their tests as fast. The
# simulation and the HIL harness, whose speed the figures are (bench/speed: the host-native loop
# ran 10 % slower with the whole tree at -O2), stay at -O3.
foreach(target lazo_board lazo_dashboard lazo_options lazo_record lazo_io lazo_plot lazo lazo_design
               lazo_control lazo_cases lazo_identify)
  target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:-O2>)
endforeach()
