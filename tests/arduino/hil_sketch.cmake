# cmake -DLAZO=<lazo> -DHEX=<sketch .hex> -DWORK=<scratch dir> -P hil_sketch.cmake
# Runs the Arduino-built SeedExperiment image (compile_sketch.cmake's) in simavr against the
# simulated RC plant with `lazo hil`, with commands sent at 2 s and 3 s, and checks it against the
# host-native run of the same scenario: every telemetry line arrives whole, no sample is missed,
# the sampling instants stay within kMaxDeviationUs of the 100-ms grid (micros() pacing: a
# best-effort grid; the bare-metal HAL's is exact), the commands are answered, and each edge ends
# within 0.02 V of the host-native run.
set(kMaxDeviationUs 50)
if(NOT EXISTS ${HEX})
  message(FATAL_ERROR "${HEX} is missing: the test arduino_sketch_compiles makes it")
endif()
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
execute_process(
  COMMAND ${LAZO} hil --firmware ${HEX} --duration 24 --no-plot --csv ${WORK}/hil.csv
          --lines ${WORK}/hil.txt --send "2:?\\n" --send "3:k 2.4 0.9594\\n" --json
  RESULT_VARIABLE rc OUTPUT_VARIABLE json ERROR_VARIABLE err)
file(WRITE ${WORK}/hil.json "${json}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "lazo hil --firmware ${HEX} failed (${rc}):\n${err}")
endif()

foreach(field lines lines_malformed missed_samples sampling_max_deviation_us)
  string(JSON ${field} GET "${json}" ${field})
endforeach()
if(lines LESS 239 OR NOT lines_malformed EQUAL 0 OR NOT missed_samples EQUAL 0)
  message(FATAL_ERROR "telemetry: ${lines} lines (240 expected), "
                      "${lines_malformed} malformed, ${missed_samples} samples missed")
endif()
# The sketch's lines are plain: they carry no sample number to count dropped lines from.
string(JSON not_measured ERROR_VARIABLE no_field GET "${json}" lines_dropped_not_measured)
if(NOT not_measured STREQUAL "plain telemetry")
  message(FATAL_ERROR "plain telemetry, yet the report says dropped lines were measured: ${json}")
endif()
if(sampling_max_deviation_us GREATER kMaxDeviationUs)
  message(FATAL_ERROR "sampling ${sampling_max_deviation_us} us off the 100-ms grid "
                      "(at most ${kMaxDeviationUs} us expected)")
endif()

# The boot line, the replies to "?" (the state, from "#fw") and to "k" (the new gains).
string(JSON board_lines GET "${json}" board_lines)
foreach(reply "#boot lazo" "#fw lazo" "#cnt n=" "#ok pi k=2.4000 z=0.95939")
  string(FIND "${board_lines}" "${reply}" at)
  if(at LESS 0)
    message(FATAL_ERROR "no reply line \"${reply}\" from the sketch; its lines: ${board_lines}")
  endif()
endforeach()

# The edges as the host-native run of the same scenario has them.
string(JSON edges LENGTH "${json}" edges)
string(JSON other_edges LENGTH "${json}" compared_with edges)
if(NOT edges EQUAL other_edges OR edges LESS 4)
  message(FATAL_ERROR "${edges} edges in simavr, ${other_edges} host-native (4 expected)")
endif()
# A non-negative JSON number of volts to whole millivolts (truncated; CMake has no floats).
function(to_millivolts value out)
  if(NOT value MATCHES "^([0-9]+)(\\.([0-9]*))?$")
    message(FATAL_ERROR "not a voltage: ${value}")
  endif()
  set(whole ${CMAKE_MATCH_1})
  string(SUBSTRING "${CMAKE_MATCH_3}000" 0 3 fraction)
  math(EXPR mv "${whole} * 1000 + 1${fraction} - 1000")
  set(${out} ${mv} PARENT_SCOPE)
endfunction()
math(EXPR last "${edges} - 1")
set(report "")
foreach(i RANGE ${last})
  string(JSON t GET "${json}" edges ${i} t)
  string(JSON y GET "${json}" edges ${i} final_value)
  string(JSON y_host GET "${json}" compared_with edges ${i} final_value)
  to_millivolts(${y} mv)
  to_millivolts(${y_host} mv_host)
  math(EXPR difference "${mv} - ${mv_host}")
  string(APPEND report "edge at ${t} s: final ${y} V, host-native ${y_host} V\n")
  if(difference GREATER 20 OR difference LESS -20)
    message(FATAL_ERROR "${report}the edge's final value differs by more than 0.02 V")
  endif()
endforeach()
message(STATUS "${lines} lines, sampling at most ${sampling_max_deviation_us} us off the grid\n"
               "${report}")
