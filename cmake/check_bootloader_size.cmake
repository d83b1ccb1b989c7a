# cmake -DELF=<bootloader.elf> -DAVR_SIZE=<avr-size> -P check_bootloader_size.cmake
# Fails when the bootloader's code does not fit 0x7E00..0x7FFD (its version word sits at 0x7FFE).
execute_process(COMMAND ${AVR_SIZE} -A ${ELF} OUTPUT_VARIABLE sections RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "avr-size cannot read ${ELF}")
endif()
string(REGEX MATCH "\\.text +([0-9]+)" text "${sections}")
set(bytes ${CMAKE_MATCH_1})
if(NOT bytes OR bytes GREATER 510)
  message(FATAL_ERROR "${ELF}: ${bytes} B of code do not fit the UNO's 512-B boot section "
                      "below its version word (510 B)")
endif()
message(STATUS "${ELF}: ${bytes} B of code in the 512-B boot section")
