# cmake -DSOURCE_DIR=... -DCLANG_FORMAT=... -P check_format.cmake: every C++ source follows
# .clang-format.
file(GLOB_RECURSE sources RELATIVE ${SOURCE_DIR}
     ${SOURCE_DIR}/firmware/*.cpp ${SOURCE_DIR}/firmware/*.hpp ${SOURCE_DIR}/hal/*.cpp
     ${SOURCE_DIR}/hal/*.hpp ${SOURCE_DIR}/host/*.cpp ${SOURCE_DIR}/host/*.hpp
     ${SOURCE_DIR}/tests/*.cpp ${SOURCE_DIR}/tests/*.hpp ${SOURCE_DIR}/bench/*.cpp)
set(unformatted "")
foreach(f IN LISTS sources)
  execute_process(COMMAND ${CLANG_FORMAT} --dry-run -Werror ${SOURCE_DIR}/${f}
                  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT rc EQUAL 0)
    list(APPEND unformatted ${f})
  endif()
endforeach()
if(unformatted)
  message(FATAL_ERROR "not formatted as .clang-format says (run clang-format -i): ${unformatted}")
endif()
list(LENGTH sources count)
message(STATUS "${count} sources follow .clang-format")
