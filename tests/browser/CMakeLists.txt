# `lazo dashboard` in a real browser: Debian's headless Chromium driven over its DevTools protocol
# by cdp.mjs (Node.js only). They fail with a message, never skip, when Chromium or node is missing.
set(driver ${CMAKE_CURRENT_SOURCE_DIR}/run_browser_test.cmake)
set(work ${CMAKE_CURRENT_BINARY_DIR})
cmake_host_system_information(RESULT cores QUERY NUMBER_OF_LOGICAL_CORES)
math(EXPR browser_processors "${cores} + 1")
foreach(mode sim port)
  string(SUBSTRING ${mode} 0 1 first)
  string(TOUPPER ${first} first)
  string(SUBSTRING ${mode} 1 -1 rest)
  set(name Browser.Dashboard${first}${rest})
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}
                   -DWORK=${work} -DLAZO=$<TARGET_FILE:lazo> -P ${driver})
  # A core of its own: the sim mode compares the page's u with the paced run's prediction,
  # which two tests a core (tools/test-all.sh's ctest -j2N on N cores) once put 2 counts off
  # (docs/build.md). PROCESSORS N + 1 of those 2N slots leaves N - 1 tests beside it, one a core
  # at most; the browser tests themselves are mostly waiting (7 CPU s in 24 s). RUN_SERIAL did it
  # by running them alone, after every other test (ctest starts no serial test while others
  # run): 24 s with the cores mostly idle. tests/costs starts them first instead.
  set_tests_properties(${name} PROPERTIES LABELS browser RESOURCE_LOCK browser
                                          PROCESSORS ${browser_processors} TIMEOUT 180)
endforeach()
