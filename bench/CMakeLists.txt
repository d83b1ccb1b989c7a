# Benchmarks: they print figures and are not tests (nothing here is asserted).
add_executable(firmware_figures firmware_figures.cpp)
target_link_libraries(firmware_figures PRIVATE lazo_hil)

find_package(benchmark REQUIRED)
add_executable(speed speed.cpp)
target_link_libraries(speed PRIVATE lazo_hil lazo_sim benchmark::benchmark)
