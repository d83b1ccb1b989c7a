# Checks of the AVR tree's images (firmware/CMakeLists.txt): check images run on the simulated
# ATmega328P by simavr's own runner, which prints their UART output (a missing image fails with
# simavr's message that it could not load it), and the production image's sections.
find_program(SIMAVR_RUN simavr REQUIRED)
add_test(NAME Avr.MulHighIsExactOnTheAtmega328p
         COMMAND ${SIMAVR_RUN} -m atmega328p -f 16000000 ${LAZO_FIRMWARE_DIR}/mul_high_check.elf)
set_tests_properties(Avr.MulHighIsExactOnTheAtmega328p PROPERTIES
                     PASS_REGULAR_EXPRESSION "mulHigh: [0-9]+ cases, 0 differ" LABELS hil TIMEOUT 60)

find_program(AVR_SIZE avr-size REQUIRED)
add_test(NAME Avr.ImageHasNoInitialisedData
         COMMAND ${CMAKE_COMMAND} -DAVR_SIZE=${AVR_SIZE} -DELF=${LAZO_FIRMWARE_DIR}/lazo.elf -P
                 ${PROJECT_SOURCE_DIR}/cmake/check_no_data.cmake)
set_tests_properties(Avr.ImageHasNoInitialisedData PROPERTIES LABELS unit)
