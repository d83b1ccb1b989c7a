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
