# The host implementation of hal/hal.hpp: a simulated UNO around the RC plant.
add_library(lazo_hal_host STATIC host_board.cpp uno_converters.cpp)
target_include_directories(lazo_hal_host PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lazo_hal_host PUBLIC lazo_core lazo_plant lazo_telemetry)
