# cmake -DAVRDUDE=... -DPORT=... -DHEX=... -P flash.cmake: upload with the UNO's bootloader.
if(NOT AVRDUDE)
  message(FATAL_ERROR "flash: avrdude not found; install it with `apt-get install avrdude`")
endif()
if(NOT EXISTS "${PORT}")
  message(FATAL_ERROR "flash: serial port ${PORT} does not exist; plug the UNO in or set "
                      "-DAVRDUDE_PORT=/dev/ttyUSB0 (or whichever port it has)")
endif()
execute_process(COMMAND ${AVRDUDE} -p m328p -c arduino -P ${PORT} -b 115200 -D -U flash:w:${HEX}:i
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "flash: avrdude failed (exit ${rc}) on ${PORT}")
endif()
