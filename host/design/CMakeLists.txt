# PI design from specs, Monte Carlo, firmware header, and the `lazo model` / `lazo design`
# commands. The command sources are part of the library; host/cli links it.
find_package(Threads REQUIRED)
add_library(lazo_design STATIC specs.cpp pi_design.cpp parallel.cpp monte_carlo.cpp
            controller_header.cpp design_plots.cpp plant_options.cpp report.cpp model_command.cpp
            design_command.cpp state_feedback_command.cpp experiment_search.cpp)
target_include_directories(lazo_design PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lazo_design PUBLIC lazo_options lazo_control lazo_lti lazo_analysis lazo_plant lazo_plot
                      lazo_sim lazo_record nlohmann_json::nlohmann_json CLI11::CLI11
                      Threads::Threads)
# Their fmt() (and design_plots.cpp's kPi) are report.hpp's (and specs.cpp's): compiled alone in
# the unity build (host/CMakeLists.txt).
set_source_files_properties(design_plots.cpp pi_design.cpp PROPERTIES
                            SKIP_UNITY_BUILD_INCLUSION ON)
