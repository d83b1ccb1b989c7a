include(GoogleTest)

# The test files check; the libraries they call do the computing, at the build type's level.
# -O1 compiles a test file up to a third faster than Release's -O3 (tests/core/supervisor_test.cpp:
# 16.5 s -> 11.0 s).
add_compile_options($<$<CONFIG:Release>:-O1>)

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
add_subdirectory(host)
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
add_subdirectory(analysis)
add_subdirectory(cli)

find_program(CLANG_FORMAT clang-format REQUIRED)
add_test(NAME clang_format
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DCLANG_FORMAT=${CLANG_FORMAT}
                 -P ${PROJECT_SOURCE_DIR}/cmake/check_format.cmake)
add_subdirectory(fuzz)
