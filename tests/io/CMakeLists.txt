# host/io: the atomic writer every output goes through; and the race of issue 27: lazo sim,
# hil --vcd and compare while a thread swaps every temporary name in the output folder for a
# symlink (needs the lazo binary and the firmware .hex).
lazo_test(io_tests atomic_file_test.cpp output_race_test.cpp LIBS lazo_io)
target_compile_definitions(io_tests PRIVATE LAZO_BINARY="$<TARGET_FILE:lazo>"
                                            LAZO_FIRMWARE_HEX="${LAZO_FIRMWARE_HEX}")
add_dependencies(io_tests lazo firmware_avr)
