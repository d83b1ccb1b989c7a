# `lazo dashboard` in a real browser: Debian's headless Chromium driven over its DevTools protocol
# by cdp.mjs (Node.js only). They fail with a message, never skip, when Chromium or node is missing.
set(driver ${CMAKE_CURRENT_SOURCE_DIR}/run_browser_test.cmake)
set(work ${CMAKE_CURRENT_BINARY_DIR})
foreach(mode sim port)
  string(SUBSTRING ${mode} 0 1 first)
  string(TOUPPER ${first} first)
  string(SUBSTRING ${mode} 1 -1 rest)
  set(name Browser.Dashboard${first}${rest})
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}
                   -DWORK=${work} -DLAZO=$<TARGET_FILE:lazo> -P ${driver})
  # Alone (RUN_SERIAL): the sim mode compares the page's u with the paced run's prediction,
  # which two tests a core (tools/test-all.sh) once put 2 counts off (docs/build.md).
  set_tests_properties(${name} PROPERTIES LABELS browser RESOURCE_LOCK browser RUN_SERIAL TRUE
                                          TIMEOUT 180)
endforeach()
