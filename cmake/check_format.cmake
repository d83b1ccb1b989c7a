# cmake -DSOURCE_DIR=... -DCLANG_FORMAT=... -P check_format.cmake: every C++ source follows
# .clang-format.
file(GLOB_RECURSE sources RELATIVE ${SOURCE_DIR}
     ${SOURCE_DIR}/firmware/*.cpp ${SOURCE_DIR}/firmware/*.hpp ${SOURCE_DIR}/hal/*.cpp
     ${SOURCE_DIR}/hal/*.hpp ${SOURCE_DIR}/host/*.cpp ${SOURCE_DIR}/host/*.hpp
     ${SOURCE_DIR}/tests/*.cpp ${SOURCE_DIR}/tests/*.hpp ${SOURCE_DIR}/bench/*.cpp)
# One clang-format for all of them: its start-up, not the formatting, was most of the time when
# it ran once a file (26 s for ~300 files, 3 s in one run). It names each file it would change
# in a "<file>:<line>:<col>: error: code should be clang-formatted" line.
execute_process(COMMAND ${CLANG_FORMAT} --dry-run -Werror ${sources}
                WORKING_DIRECTORY ${SOURCE_DIR}
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
set(unformatted "")
string(REGEX MATCHALL "[^\n]+:[0-9]+:[0-9]+: (error|warning): code should be clang-formatted"
       flagged "${err}")
foreach(line IN LISTS flagged)
  string(REGEX REPLACE ":[0-9]+:[0-9]+: (error|warning): .*" "" f "${line}")
  list(APPEND unformatted ${f})
endforeach()
list(REMOVE_DUPLICATES unformatted)
if(NOT rc EQUAL 0 AND NOT unformatted)
  message(FATAL_ERROR "${CLANG_FORMAT} failed (exit ${rc}) and named no file: ${err}")
endif()
if(unformatted)
  message(FATAL_ERROR "not formatted as .clang-format says (run clang-format -i): ${unformatted}")
endif()
list(LENGTH sources count)
message(STATUS "${count} sources follow .clang-format")
