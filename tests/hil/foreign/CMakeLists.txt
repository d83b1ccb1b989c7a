# Foreign images for the simulated bench (tests/hil/foreign_test.cpp), built in the AVR tree:
# foreign_sketch.c in its variants, each as .elf and .hex in build/avr/foreign/.
function(lazo_foreign_image name)
  add_executable(${name}.elf foreign_sketch.c)
  target_compile_definitions(${name}.elf PRIVATE ${ARGN})
  target_compile_options(${name}.elf PRIVATE -Os -Wall -Wextra)
  set_target_properties(${name}.elf PROPERTIES SUFFIX "")
  add_custom_command(TARGET ${name}.elf POST_BUILD
    COMMAND ${AVR_OBJCOPY} -O ihex -R .eeprom ${name}.elf ${name}.hex
    BYPRODUCTS ${name}.hex)
endfunction()
lazo_foreign_image(foreign_grid TIMING_GRID=1)
lazo_foreign_image(foreign_delay TIMING_GRID=0)
lazo_foreign_image(foreign_no_a2 OUTPUT_CHANNEL=0)
lazo_foreign_image(foreign_no_pwm DRIVE_PWM=0)
lazo_foreign_image(foreign_pin9 TIMING_GRID=0 PWM_PIN9=1)
