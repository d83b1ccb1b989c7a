# AVR build tree: lazo.elf / lazo.hex, the production image. Its controller record comes from
# firmware/core/controller_config.hpp, or from a header of `lazo design --emit-header`
# (-DLAZO_CONTROLLER_HEADER=<file>); the image carries it in its descriptor.
set(LAZO_CONTROLLER_HEADER "" CACHE FILEPATH "Header from `lazo design --emit-header` (optional)")

# Size flags, measured on this image (docs/firmware.md): prologues and epilogues as calls into
# libgcc (the big functions save up to 18 registers each), no switch tables (they sit in RAM) and
# a few GCC 5 passes that grow AVR code at -Os (greedy search, each flag kept only while it
# shrank the image). LTO optimises at link time, so the link gets them too.
set(avr_size_flags -mcall-prologues -fno-tree-switch-conversion -fno-early-inlining
    -fno-split-wide-types -fno-tree-pre -fno-gcse -fno-tree-loop-ivcanon -fno-tree-vrp
    -fno-ipa-sra -fno-move-loop-invariants -fno-tree-fre -mstrict-X -fno-inline-small-functions)
set(avr_flags -Os -mrelax -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti
    -fno-threadsafe-statics -fno-use-cxa-atexit -flto ${avr_size_flags} -Wall -Wextra)

add_executable(lazo.elf
  main.cpp core/application.cpp core/command.cpp core/names.cpp core/settings_store.cpp
  core/state_feedback.cpp core/supervisor.cpp core/telemetry.cpp core/text_format.cpp ${PROJECT_SOURCE_DIR}/hal/avr/hal_avr.cpp)
target_include_directories(lazo.elf PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/hal/avr)
target_compile_options(lazo.elf PRIVATE ${avr_flags})
if(LAZO_CONTROLLER_HEADER)
  target_compile_definitions(lazo.elf PRIVATE LAZO_CONTROLLER_HEADER="${LAZO_CONTROLLER_HEADER}")
endif()
target_link_options(lazo.elf PRIVATE -Os -flto -mrelax ${avr_size_flags} -Wl,--gc-sections)
set_target_properties(lazo.elf PROPERTIES SUFFIX "")
add_custom_command(TARGET lazo.elf POST_BUILD
  COMMAND ${AVR_OBJCOPY} -O ihex -R .eeprom lazo.elf lazo.hex
  COMMAND ${AVR_SIZE} -C --mcu=${AVR_MCU} lazo.elf
  BYPRODUCTS lazo.hex
  COMMENT "lazo.hex")

set(AVRDUDE_PORT /dev/ttyACM0 CACHE STRING "Serial port of the UNO for `flash`")
find_program(AVRDUDE avrdude)
add_custom_target(flash
  COMMAND ${CMAKE_COMMAND} -DAVRDUDE=${AVRDUDE} -DPORT=${AVRDUDE_PORT}
          -DHEX=${CMAKE_CURRENT_BINARY_DIR}/lazo.hex -P ${PROJECT_SOURCE_DIR}/cmake/flash.cmake
  DEPENDS lazo.elf USES_TERMINAL)

# A check image for the simulated ATmega328P (tests/avr): the state feedback's assembly product
# against 64-bit arithmetic on the AVR itself; the host tree's test runs it in simavr.
add_executable(mul_high_check.elf ${PROJECT_SOURCE_DIR}/tests/avr/mul_high_check.cpp
               core/state_feedback.cpp)
target_include_directories(mul_high_check.elf PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(mul_high_check.elf PRIVATE -Os -fno-exceptions -fno-rtti -Wall -Wextra)
set_target_properties(mul_high_check.elf PROPERTIES SUFFIX "")

# The UNO's bootloader for the simulated UNO (host/hil): Optiboot 4.4 built from the source in
# Debian's arduino-core-avr with its atmega328 target's options (LED_START_FLASHES=3, 115200
# baud, 16 MHz). The package's own optiboot_atmega328.hex does not fit its 512-B section: built
# with avr-gcc 5.4 it is 532 B, its last 20 bytes lie past the flash's end and the version word
# at 0x7FFE overwrites an instruction of watchdogConfig(). Four code-size flags of GCC 5 (and
# relaxation) bring it to 500 B, below 0x7FFE, as the 4.3-built original was.
set(OPTIBOOT_SOURCE /usr/share/arduino/hardware/arduino/avr/bootloaders/optiboot/optiboot.c
    CACHE FILEPATH "Optiboot's source (Debian's arduino-core-avr)")
if(EXISTS ${OPTIBOOT_SOURCE})
  add_executable(optiboot_atmega328.elf ${OPTIBOOT_SOURCE})
  # F_CPU comes from the toolchain file (16 MHz).
  target_compile_definitions(optiboot_atmega328.elf PRIVATE LED_START_FLASHES=3 BAUD_RATE=115200)
  target_compile_options(optiboot_atmega328.elf PRIVATE -Os -fno-inline-small-functions
    -fno-split-wide-types -mrelax -fno-jump-tables -fno-tree-scev-cprop -fno-caller-saves
    -ffreestanding -fno-move-loop-invariants)
  target_link_options(optiboot_atmega328.elf PRIVATE -Wl,--section-start=.text=0x7e00
    -Wl,--section-start=.version=0x7ffe -Wl,--relax -Wl,--gc-sections -nostartfiles -nostdlib)
  set_target_properties(optiboot_atmega328.elf PROPERTIES SUFFIX "")
  add_custom_command(TARGET optiboot_atmega328.elf POST_BUILD
    # Refuses a build that grew past its section (into the version word).
    COMMAND ${CMAKE_COMMAND} -DELF=optiboot_atmega328.elf -DAVR_SIZE=${AVR_SIZE}
            -P ${PROJECT_SOURCE_DIR}/cmake/check_bootloader_size.cmake
    COMMAND ${AVR_OBJCOPY} -j .text -j .data -j .version --set-section-flags .version=alloc,load
            -O ihex optiboot_atmega328.elf optiboot_atmega328.hex
    BYPRODUCTS optiboot_atmega328.hex
    COMMENT "optiboot_atmega328.hex (the UNO's bootloader, for the simulated UNO)")
else()
  message(STATUS "No ${OPTIBOOT_SOURCE} (Debian's arduino-core-avr): the simulated UNO runs "
                 "without its bootloader")
endif()
