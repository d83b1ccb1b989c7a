# `lazo dashboard`, a local web page (cpp-httplib, Chart.js from Debian) on the board or
# the simulated UNO.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
set(page_cpp ${CMAKE_CURRENT_BINARY_DIR}/page_html.cpp)
add_custom_command(
  OUTPUT ${page_cpp}
  COMMAND ${CMAKE_COMMAND} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/page.html -DOUT=${page_cpp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_page.cmake
  DEPENDS page.html embed_page.cmake
  COMMENT "Embedding the dashboard's page")
add_library(lazo_dashboard STATIC session.cpp links.cpp server.cpp dashboard_command.cpp
                                  ${page_cpp})
target_include_directories(lazo_dashboard PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lazo_dashboard PUBLIC lazo_sim lazo_hil lazo_board lazo_control
                      lazo_telemetry lazo_record CLI11::CLI11 nlohmann_json::nlohmann_json
                      PRIVATE PkgConfig::HTTPLIB)
