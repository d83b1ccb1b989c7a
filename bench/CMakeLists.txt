# Benchmarks: they print figures and are not tests (nothing here is asserted).
add_executable(firmware_figures firmware_figures.cpp)
target_link_libraries(firmware_figures PRIVATE lazo_hil)
