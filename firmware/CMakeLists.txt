# AVR build tree: one .elf/.hex per anti-windup policy; lazo.hex is the seed's (no anti-windup).
set(LAZO_CONTROLLER_HEADER "" CACHE FILEPATH "Header from `lazo design --emit-header` (optional)")

set(avr_flags -Os -mrelax -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti
    -fno-threadsafe-statics -fno-use-cxa-atexit -flto -Wall -Wextra)

function(lazo_firmware name anti_windup)
  add_executable(${name}.elf
    main.cpp core/application.cpp core/telemetry.cpp ${PROJECT_SOURCE_DIR}/hal/avr/hal_avr.cpp)
  target_include_directories(${name}.elf PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(${name}.elf PRIVATE ${avr_flags})
  target_compile_definitions(${name}.elf PRIVATE LAZO_ANTI_WINDUP=${anti_windup})
  if(LAZO_CONTROLLER_HEADER)
    target_compile_definitions(${name}.elf PRIVATE LAZO_CONTROLLER_HEADER="${LAZO_CONTROLLER_HEADER}")
  endif()
  target_link_options(${name}.elf PRIVATE -Os -flto -mrelax -Wl,--gc-sections)
  set_target_properties(${name}.elf PROPERTIES SUFFIX "")
  add_custom_command(TARGET ${name}.elf POST_BUILD
    COMMAND ${AVR_OBJCOPY} -O ihex -R .eeprom ${name}.elf ${name}.hex
    COMMAND ${AVR_SIZE} -C --mcu=${AVR_MCU} ${name}.elf
    BYPRODUCTS ${name}.hex
    COMMENT "${name}.hex (${anti_windup})")
endfunction()

lazo_firmware(lazo kNone)
lazo_firmware(lazo-clamp-state kClampState)
lazo_firmware(lazo-conditional kConditional)

set(AVRDUDE_PORT /dev/ttyACM0 CACHE STRING "Serial port of the UNO for `flash`")
find_program(AVRDUDE avrdude)
add_custom_target(flash
  COMMAND ${CMAKE_COMMAND} -DAVRDUDE=${AVRDUDE} -DPORT=${AVRDUDE_PORT}
          -DHEX=${CMAKE_CURRENT_BINARY_DIR}/lazo.hex -P ${PROJECT_SOURCE_DIR}/cmake/flash.cmake
  DEPENDS lazo.elf USES_TERMINAL)
