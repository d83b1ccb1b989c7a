# Runs one libFuzzer harness: a fresh working corpus (so a run depends only on the seed and the
# checked-in corpus, which libFuzzer only reads), a fixed -seed, RUNS inputs (0: no limit) within
# SECONDS. Prints the inputs run and the time; fails on a crash, a sanitizer report or a leak.
if(NOT FUZZER OR FUZZER STREQUAL "NOTFOUND")
  message(FATAL_ERROR "fuzz: clang++ with libFuzzer was not found at configure time: install "
                      "clang (tools/setup.sh does) and re-run cmake")
endif()
if(NOT MAXLEN)
  set(MAXLEN 512)
endif()
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(args -seed=1 -max_total_time=${SECONDS} -max_len=${MAXLEN} -print_final_stats=1
         -artifact_prefix=${WORK}/)
if(RUNS GREATER 0)
  list(APPEND args -runs=${RUNS})
endif()
string(TIMESTAMP start "%s")
execute_process(COMMAND ${FUZZER} ${args} ${WORK} ${CORPUS} RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(TIMESTAMP end "%s")
math(EXPR wall "${end} - ${start}")
get_filename_component(name ${FUZZER} NAME)
set(runs "?")
set(seconds "?")
if(err MATCHES "Done ([0-9]+) runs in ([0-9]+) second")
  set(runs "${CMAKE_MATCH_1}")
  set(seconds "${CMAKE_MATCH_2}")
elseif(err MATCHES "stat::number_of_executed_units: *([0-9]+)")
  set(runs "${CMAKE_MATCH_1}")
endif()
if(NOT rc EQUAL 0)
  message("${err}")
  message(FATAL_ERROR "${name}: failed (exit ${rc}) after ${runs} inputs; the input is in ${WORK}")
endif()
message("${name}: ${runs} inputs in ${seconds} s (libFuzzer; ${wall} s wall with start-up), "
        "no crash, no sanitizer report, no leak")
