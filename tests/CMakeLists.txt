include(GoogleTest)

# The test files check; the libraries they call do the computing, at the build type's level.
# -O1 compiles a test file up to a third faster than Release's -O3 (tests/core/supervisor_test.cpp:
# 16.5 s -> 11.0 s).
add_compile_options($<$<CONFIG:Release>:-O1>)
# Unity builds here too (LAZO_UNITY_BUILD, host/CMakeLists.txt): a test executable's files
# compiled eight at a time, GoogleTest's and the libraries' headers once per batch; an area's
# tests of one label are one executable (docs/build.md). Names in the anonymous namespaces of
# one executable's files must differ.
set(CMAKE_UNITY_BUILD ${LAZO_UNITY_BUILD})

# lazo_test(name sources... LIBS libs...): one GoogleTest executable, its tests discovered by ctest.
# Every test ends in seconds (minutes under the sanitizers): TIMEOUT turns a hang into a failure
# long before ctest's default 25 minutes.
function(lazo_test name)
  cmake_parse_arguments(arg "" "" "LIBS" ${ARGN})
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})  # tests/support
  target_link_libraries(${name} PRIVATE ${arg_LIBS} GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit TIMEOUT 600)
endfunction()

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(telemetry)
add_subdirectory(analysis)
add_subdirectory(hil)
add_subdirectory(avr)
add_subdirectory(lti)
add_subdirectory(design)
add_subdirectory(control)
add_subdirectory(cases)
add_subdirectory(identify)
add_subdirectory(board)
add_subdirectory(arduino)
add_subdirectory(sketches)
add_subdirectory(record)
add_subdirectory(io)
add_subdirectory(browser)
add_subdirectory(dashboard)
add_subdirectory(cli)

find_program(CLANG_FORMAT clang-format REQUIRED)
add_test(NAME clang_format
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DCLANG_FORMAT=${CLANG_FORMAT}
                 -P ${PROJECT_SOURCE_DIR}/cmake/check_format.cmake)
add_subdirectory(tools)
add_subdirectory(fuzz)

# No function in host/ over 80 lines but those in tests/support/long_functions.txt, each at most
# as long as its ceiling there (a ratchet); prints the longest ten.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME function_lengths
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/function_lengths.py
                 --root ${PROJECT_SOURCE_DIR}
                 --check ${PROJECT_SOURCE_DIR}/tests/support/long_functions.txt)
# The same check on a planted tree: a function of 81 lines not listed and one grown past its
# ceiling are refused, both named (the tool exits 1 exactly when it prints a problem), the one of
# 80 lines is not.
set(planted ${PROJECT_SOURCE_DIR}/tests/support/planted_long_functions)
add_test(NAME function_lengths_refuses_planted_long_functions
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/function_lengths.py
                 --root ${planted} --check ${planted}/long_functions.txt)
set_tests_properties(function_lengths_refuses_planted_long_functions PROPERTIES
  PASS_REGULAR_EXPRESSION
    "grown is 83 lines, longer than its ceiling of 82.*plantedLong is 81 lines, over the limit of 80.*2 problem"
  FAIL_REGULAR_EXPRESSION "atTheLimit is")

# Last: the COST of the longest tests, for ctest's first run on a fresh tree (tests/costs).
add_subdirectory(costs)
