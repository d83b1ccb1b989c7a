# libFuzzer harnesses, built with Debian's clang (ASan + UBSan) by a custom command, since the
# host tree is built with gcc. Each runs in the suite for a bounded number of inputs from a fixed
# seed (label fuzz) and for a minute by `cmake --build build --target fuzz_long`.
find_program(LAZO_CLANGXX NAMES clang++ clang++-16 clang++-15 clang++-14)

# Inputs each fuzzer runs in the test suite, and seconds each runs in fuzz_long (-D to change).
if(NOT DEFINED LAZO_FUZZ_RUNS)
  set(LAZO_FUZZ_RUNS 30000)
endif()
if(NOT DEFINED LAZO_FUZZ_LONG_SECONDS)
  set(LAZO_FUZZ_LONG_SECONDS 60)
endif()
set(fuzz_flags -std=c++17 -g -O1 -fsanitize=fuzzer,address,undefined
               -fno-sanitize-recover=all -fno-omit-frame-pointer -I${PROJECT_SOURCE_DIR}
               -I${PROJECT_SOURCE_DIR}/hal/host)
set(src ${PROJECT_SOURCE_DIR})
set(fuzz_telemetry_parser_sources ${src}/host/telemetry/telemetry_parser.cpp)
set(fuzz_csv_reader_sources ${src}/host/telemetry/csv.cpp ${src}/host/telemetry/telemetry_parser.cpp
                            ${src}/host/io/atomic_file.cpp)
set(fuzz_hex_loader_sources ${src}/host/record/firmware_image.cpp)
set(fuzz_hex_loader_libs -lelf)
set(fuzz_command_parser_sources ${src}/firmware/core/command.cpp ${src}/firmware/core/names.cpp)

# Inputs longer than this are cut: the hex loader's corpus holds a whole image.
set(fuzz_hex_loader_maxlen 32768)
set(long_commands)
foreach(name telemetry_parser csv_reader hex_loader command_parser)
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set(maxlen 512)
  if(fuzz_${name}_maxlen)
    set(maxlen ${fuzz_${name}_maxlen})
  endif()
  if(LAZO_CLANGXX)
    set(exe ${CMAKE_CURRENT_BINARY_DIR}/fuzz_${name})
    # Through the compiler launcher like every other compile (ccache, or tools/time-compile.sh,
    # which counts it in tools/build-times.sh's report).
    add_custom_command(
      OUTPUT ${exe}
      COMMAND ${CMAKE_CXX_COMPILER_LAUNCHER} ${LAZO_CLANGXX} ${fuzz_flags} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp
              ${fuzz_${name}_sources} ${fuzz_${name}_libs} -o ${exe}
      DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_require.hpp
              ${fuzz_${name}_sources}
      COMMENT "clang++ libFuzzer + ASan + UBSan: fuzz_${name}"
      VERBATIM)
    add_custom_target(fuzz_${name}_build ALL DEPENDS ${exe})
    add_test(NAME fuzz.${name}
             COMMAND ${CMAKE_COMMAND} -DFUZZER=${exe} -DCORPUS=${corpus}
                     -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work/${name} -DRUNS=${LAZO_FUZZ_RUNS} -DMAXLEN=${maxlen}
                     -DSECONDS=30 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
    list(APPEND long_commands
         COMMAND ${CMAKE_COMMAND} -DFUZZER=${exe} -DCORPUS=${corpus}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work_long/${name} -DRUNS=0 -DMAXLEN=${maxlen}
                 -DSECONDS=${LAZO_FUZZ_LONG_SECONDS} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
  else()
    # Never skipped silently: without clang the fuzz tests fail and say what to install.
    add_test(NAME fuzz.${name}
             COMMAND ${CMAKE_COMMAND} -DFUZZER=NOTFOUND -P
                     ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
  endif()
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 300)
endforeach()

if(LAZO_CLANGXX)
  add_custom_target(fuzz_long ${long_commands} USES_TERMINAL
                    COMMENT "each fuzzer for ${LAZO_FUZZ_LONG_SECONDS} s")
  add_dependencies(fuzz_long fuzz_telemetry_parser_build fuzz_csv_reader_build
                   fuzz_hex_loader_build fuzz_command_parser_build)
endif()
