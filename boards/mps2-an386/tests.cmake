# The cortex-m4 board's own tests: that an image boots, prints and exits with
# main's status under qemu, that faults end a test instead of hanging it, and
# that the heap/exception link ban actually bites. board.cmake includes this
# at the end of the top-level CMakeLists (deferred: hal/ and
# enable_testing() exist by then), so the top level needs no line for it.
include_guard(GLOBAL)
set(board_dir ${CMAKE_CURRENT_LIST_DIR})

mien_add_m4_image(m4_smoke SOURCES ${board_dir}/smoke/smoke.cpp)
mien_add_m4_image(m4_exit_status SOURCES ${board_dir}/smoke/exit_status.cpp)
mien_add_m4_image(m4_fault SOURCES ${board_dir}/smoke/fault.cpp)

mien_add_qemu_test(m4_smoke m4_smoke EXPECTED_FILE ${board_dir}/smoke/smoke.expected)
# main's non-zero return reaches qemu's exit status exactly...
mien_add_qemu_test(m4_exit_status_is_main_return m4_exit_status EXPECTED_STATUS 3)
# ...and so a test expecting success fails on it.
mien_add_qemu_test(m4_nonzero_main_fails_test m4_exit_status)
set_tests_properties(m4_nonzero_main_fails_test PROPERTIES WILL_FAIL TRUE)
# HardFault (exception 3) is reported as 128 + 3, well before the timeout.
mien_add_qemu_test(m4_fault_is_reported m4_fault EXPECTED_STATUS 131 TIMEOUT 20)

mien_add_m4_link_ban_test(m4_link_ban_malloc SOURCES ${board_dir}/canary/uses_malloc.cpp
  SYMBOLS malloc free)
mien_add_m4_link_ban_test(m4_link_ban_new SOURCES ${board_dir}/canary/uses_new.cpp
  SYMBOLS _Znwj _ZdlPvj)
mien_add_m4_link_ban_test(m4_link_ban_exceptions SOURCES ${board_dir}/canary/throws.cpp
  SYMBOLS __cxa_allocate_exception __cxa_throw __cxa_begin_catch __gxx_personality_v0)
set_source_files_properties(${board_dir}/canary/throws.cpp PROPERTIES COMPILE_OPTIONS -fexceptions)
mien_add_m4_link_ban_test(m4_link_ban_printf SOURCES ${board_dir}/canary/uses_printf.cpp
  SYMBOLS _malloc_r)

# The flash/RAM budgets of mien_add_m4_image bite: an image over its RAM
# budget does not link.
mien_add_m4_image(m4_over_ram_budget_image EXCLUDE_FROM_ALL SOURCES ${board_dir}/canary/over_budget.cpp
  STACK_SIZE 4096 RAM_BUDGET 24576)  # 4 KiB stack + 32 KiB array
add_test(NAME m4_ram_budget_enforced
  COMMAND ${MIEN_COMMON_BOARD_DIR}/expect-link-message.sh ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR}
          m4_over_ram_budget_image "exceeds its RAM budget")
set_tests_properties(m4_ram_budget_enforced PROPERTIES TIMEOUT 120 LABELS "m4;link-ban" RESOURCE_LOCK mien_build_tree)

# No floating point in the tick path: the engine, the tick loop, the cue
# decoder and the HID device core hold no FPU instruction and call no
# soft-float or libm routine (-Wdouble-promotion and -Wfloat-conversion
# catch most at compile time; this reads what the compiler actually
# emitted). The canary proves the check bites.
find_program(MIEN_ARM_OBJDUMP arm-none-eabi-objdump REQUIRED)
find_program(MIEN_ARM_NM arm-none-eabi-nm REQUIRED)
set(float_check ${MIEN_COMMON_BOARD_DIR}/check-no-float.sh)
add_test(NAME engine.m4_no_floating_point
  COMMAND ${float_check} ${MIEN_ARM_OBJDUMP} ${MIEN_ARM_NM}
          $<TARGET_FILE:mien_engine> $<TARGET_FILE:mien_firmware_loop> $<TARGET_FILE:mien_cue>
          $<TARGET_FILE:mien_hid_device> $<TARGET_FILE:mien_hal_hid_protocol>)
add_library(m4_float_canary STATIC ${board_dir}/canary/uses_float.cpp)
target_link_libraries(m4_float_canary PRIVATE mien_warnings)
add_test(NAME engine.m4_float_check_finds_fpu_instructions
  COMMAND ${float_check} --expect "canary_scale.* v[a-z]+\\.f32" ${MIEN_ARM_OBJDUMP} ${MIEN_ARM_NM} $<TARGET_FILE:m4_float_canary>)
add_test(NAME engine.m4_float_check_finds_soft_float_calls
  COMMAND ${float_check} --expect "calls __aeabi_ddiv" ${MIEN_ARM_OBJDUMP} ${MIEN_ARM_NM} $<TARGET_FILE:m4_float_canary>)
set_tests_properties(engine.m4_no_floating_point engine.m4_float_check_finds_fpu_instructions
  engine.m4_float_check_finds_soft_float_calls PROPERTIES LABELS "m4" TIMEOUT 60)
