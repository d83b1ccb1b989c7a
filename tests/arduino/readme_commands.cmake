# cmake -DREADME=<README.md> -DBUILD=<build dir> -DWORK=<scratch dir> -P readme_commands.cmake
# Runs the README's arduino-builder block exactly as it stands (the fenced block after the
# "arduino-builder commands" marker), with sh -e, in WORK where `build` links to the build: the
# library ZIP, unpacked as Add .ZIP Library does, SeedExperiment compiled for the UNO with the
# DECIMAL_DIG workaround. Fails when the block is missing, a command fails, or no .hex results.
file(READ ${README} text)
string(FIND "${text}" "<!-- arduino-builder commands:" at)
if(at LESS 0)
  message(FATAL_ERROR "${README}: no '<!-- arduino-builder commands:' marker")
endif()
string(SUBSTRING "${text}" ${at} -1 rest)
if(NOT rest MATCHES "```sh\n(.*)")
  message(FATAL_ERROR "${README}: no ```sh block after the arduino-builder marker")
endif()
set(rest "${CMAKE_MATCH_1}")
string(FIND "${rest}" "```" end)
string(SUBSTRING "${rest}" 0 ${end} block)

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
file(CREATE_LINK ${BUILD} ${WORK}/build SYMBOLIC)
file(WRITE ${WORK}/commands.sh "${block}")
execute_process(COMMAND sh -e ${WORK}/commands.sh WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc
                OUTPUT_VARIABLE out ERROR_VARIABLE out)
file(WRITE ${WORK}/commands.log "${out}")
if(NOT rc EQUAL 0)
  string(REGEX REPLACE "\"/[^\n]*\n" "" messages "${out}")
  message(FATAL_ERROR "the README's arduino-builder block failed (${rc}; log ${WORK}/commands.log):\n"
                      "${block}\n${messages}")
endif()
set(hex ${WORK}/out/SeedExperiment/SeedExperiment.ino.hex)
if(NOT EXISTS ${hex} OR NOT out MATCHES "Sketch uses [0-9]+ bytes")
  message(FATAL_ERROR "the README's block ran but made no ${hex} (log ${WORK}/commands.log)")
endif()
string(REGEX MATCH "Sketch uses [^\n]*" sketch "${out}")
string(REGEX MATCH "Global variables use [^\n]*" ram "${out}")
message(STATUS "the README's arduino-builder block: ${hex}\n${sketch}\n${ram}")
