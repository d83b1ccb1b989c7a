# host/io: the atomic writer every output goes through.
lazo_test(io_test atomic_file_test.cpp LIBS lazo_io)

# The race of issue 27: lazo sim, hil --vcd and compare while a thread swaps every temporary name
# in the output folder for a symlink (needs the lazo binary and the firmware .hex).
lazo_test(io_race_test output_race_test.cpp)
target_compile_definitions(io_race_test PRIVATE LAZO_BINARY="$<TARGET_FILE:lazo>"
                                                LAZO_FIRMWARE_HEX="${LAZO_FIRMWARE_HEX}")
add_dependencies(io_race_test lazo firmware_avr)
