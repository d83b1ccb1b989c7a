# cmake -DLAZO=<lazo> -DARGS=<;-list> -DREGEX=<regex> -P expect_failure.cmake
# Passes only when lazo exits non-zero and its stderr matches REGEX.
execute_process(COMMAND ${LAZO} ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0)
  message(FATAL_ERROR "lazo ${ARGS} exited 0; expected a failure.\nstdout: ${out}\nstderr: ${err}")
endif()
if(NOT err MATCHES "${REGEX}")
  message(FATAL_ERROR "lazo ${ARGS} exited ${rc} but stderr does not match '${REGEX}':\n${err}")
endif()
message(STATUS "exit ${rc}: ${err}")
