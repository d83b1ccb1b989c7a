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
run("poles: -220 \\+- j927.73" rlc --step-log ${WORK}/rlc.csv --csv ${WORK}/rlc_out.csv)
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
