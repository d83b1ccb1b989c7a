# lazo rlc --step-log, lazo identify --rlc on it, lazo motor log + identify, lazo identify on the
# RC ladder's own log: each must exit 0 and print the expected figures.
file(MAKE_DIRECTORY ${WORK})
function(run expect)
  execute_process(COMMAND ${LAZO} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "lazo ${ARGN} failed (${rc}):\n${out}\n${err}")
  endif()
  if(NOT out MATCHES "${expect}")
    message(FATAL_ERROR "lazo ${ARGN}: output does not match '${expect}':\n${out}")
  endif()
endfunction()
function(run_without unexpected)
  execute_process(COMMAND ${LAZO} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "lazo ${ARGN} failed (${rc}):\n${out}\n${err}")
  endif()
  if(out MATCHES "${unexpected}")
    message(FATAL_ERROR "lazo ${ARGN}: output has '${unexpected}':\n${out}")
  endif()
endfunction()
run("poles: -220 \\+- j927.73" rlc --step-log ${WORK}/rlc.csv --csv ${WORK}/rlc_out.csv)
# Euler's factor per step against the exact one, closed form for the seed's h = 2 pi/(100 wd):
# |1 + h p| = 0.98710 > e^(h Re p) = 0.98521: Euler damps the oscillation less.
run("\\|1 \\+ h p\\| = 0\\.9871[0-9]* where the exact factor is \\|e\\^\\(h p\\)\\| = 0\\.9852[0-9]*: with the rule's h Euler damps that mode less"
    rlc)
# The identified circuit has real poles: at its fastest, -7526 1/s, and h = 2 pi/(100 |p|),
# |1 + h p| = 1 - 2 pi/100 = 0.93717 < e^(-2 pi/100) = 0.93910: Euler damps it more. Its own
# circuit, so no seed figures beside it.
run("= 0\\.93716[0-9]* where the exact factor is \\|e\\^\\(h p\\)\\| = 0\\.9391[0-9]*: with the rule's h Euler damps that mode more"
    rlc --r 282.3 --l 0.0294 --c 2.177e-6)
run_without("\\(seed" rlc --r 282.3 --l 0.0294 --c 2.177e-6)
# The item-1 circuit oscillates (zeta 0.23): its log is not suggested for Chen's method.
run("not overdamped \\(zeta <= 1\\).*--log-r above 953\\.5 Ohm"
    rlc --step-log ${WORK}/rlc_item1.csv --log-r 220 --log-l 0.5 --log-c 2.2e-6)
# The log's circuit is the seed's identified one: R 282.3, L 29.4 mH, C 2.177 uF.
run("C = median .* = 2.17[6-8][0-9]* uF.*R = \\(T1 \\+ T2\\)/C = 28[1-3]\\.[0-9]+ Ohm,  L = T1 T2 / C = 29\\.[3-5]"
    identify --log ${WORK}/rlc.csv --input-column ve --output-column vc --rlc --current-column i)
run("wrote" identify --write-ladder-log ${WORK}/ladder.csv)
# The ladder's poles from its own step, within 2 % (read from --json).
execute_process(COMMAND ${LAZO} identify --log ${WORK}/ladder.csv --compare-ladder --json
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "lazo identify --compare-ladder failed: ${err}")
endif()
foreach(i 0 1)
  string(JSON e GET "${out}" ladder pole_error_percent ${i})
  if(e GREATER 2 OR e LESS -2)
    message(FATAL_ERROR "ladder pole ${i} off by ${e} %")
  endif()
endforeach()
run("wrote" motor log --out ${WORK}/motor.csv)
run("Ra  *2\\.4[01][0-9]* *2\\.415" motor identify --log ${WORK}/motor.csv)
# Item 4's seed run: the speed enters the 2 % band only at its end (the 24 ms run does not reach
# it), so the report says when instead of "still holds the reference".
run("in the band since t = 24\\.[0-9]+ ms\n  \\(it reached the band in the run's second half"
    motor speed --no-search)
run("never reached the reference band" motor speed --no-search --duration 0.024)
# Item 6: the seed's words on its two gain sets only when those are the gains run.
run("seed: the suggested gains were 'very slow'" motor angle)
run_without("seed: the suggested gains" motor angle --kp 2000 --ki-pid 5000)
