# Shared build glue for arm-none-eabi bare-metal boards (Cortex-M, newlib,
# semihosting under qemu-system-arm). A board's board.cmake sets, before
# including this file: MIEN_M4_LINKER_SCRIPT and MIEN_M4_STARTUP_SOURCE (its
# linker script and startup) and MIEN_M4_QEMU_MACHINE (qemu-system-arm -M).
# The toolchain file for the CPU is beside this one
# (arm-none-eabi-cortex-m4.cmake).
#
# Public functions (available after this file is included):
#
#   mien_add_m4_image(<target>
#       SOURCES <file>...            # the image's own sources (at least one, with main)
#       [LIBS <lib>...]              # libraries to link (e.g. mien_engine)
#       [STACK_SIZE <bytes>]         # default 64 KiB (linker.ld)
#       [FLASH_BUDGET <bytes>]       # the link fails if the image needs more flash
#       [RAM_BUDGET <bytes>]         # ... or more RAM (stack + .data + .bss)
#       [EXCLUDE_FROM_ALL])
#     -> ELF ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/<target>.elf and <target>.map,
#        linked with linker.ld + startup.cpp + mien_hal_baremetal. The link
#        fails if anything needs the heap or C++ exception support.
#
#   mien_add_qemu_test(<test-name> <image-target>
#       [EXPECTED_FILE <file>]       # semihosted stdout must equal it byte for byte
#       [EXPECTED_STATUS <n>]        # qemu exit status (default 0 = main returned 0)
#       [TIMEOUT <seconds>]          # default 60; qemu is killed after it
#       [ARGS <word>...])            # the image's semihosting command line
#
#   mien_add_m4_link_ban_test(<test-name>
#       SOURCES <file>...            # an image that must NOT link
#       SYMBOLS <symbol>...          # banned symbols its link error must name
#       [LIBS <lib>...])
#     -> an EXCLUDE_FROM_ALL image plus a test that builds it and passes only
#        if the build fails with "undefined reference to `__wrap_<symbol>'"
#        for every listed symbol.

set(MIEN_BAREMETAL ON)
set(MIEN_COMMON_BOARD_DIR ${CMAKE_CURRENT_LIST_DIR})
set(MIEN_M4_QEMU_RUNNER ${MIEN_COMMON_BOARD_DIR}/run-qemu.sh)
set(MIEN_M4_LINK_FAILURE_CHECK ${MIEN_COMMON_BOARD_DIR}/expect-link-failure.sh)
find_program(MIEN_QEMU_SYSTEM_ARM qemu-system-arm)
if(NOT MIEN_QEMU_SYSTEM_ARM)
  message(WARNING "qemu-system-arm not found: the bare-metal qemu tests will fail")
  set(MIEN_QEMU_SYSTEM_ARM qemu-system-arm)
endif()

# The heap and C++ exceptions are banned from every image (DESIGN.md: "no
# heap, no exceptions" with a build that enforces it, modm style).
#
# Mechanism: the image is linked with -Wl,--wrap=<symbol> for each symbol
# below and nothing defines __wrap_<symbol>. ld then redirects every
# undefined reference to <symbol>, from our objects and from archive members
# alike (newlib's printf -> _malloc_r, libstdc++'s __throw_* ->
# __cxa_allocate_exception), to __wrap_<symbol>, and the link fails with
# "undefined reference to `__wrap_<symbol>'" naming the banned symbol and
# the object that wanted it. Unlike deleting or poisoning definitions, this
# works whether or not the real definition is in libc, and it needs no
# post-link scan. Limits: a weak reference (newlib's atexit tests `if
# (malloc)`) stays a harmless null; an explicit __real_<symbol> would get
# through (nobody writes that by accident).
#
# Only the primitives are listed: everything that allocates (strdup, stdio,
# std::string growth) reaches one of them. Names are the 32-bit Itanium
# manglings (size_t = unsigned int = j).
set(MIEN_M4_BANNED_SYMBOLS
  # C heap, newlib's reentrant forms, and the break it grows from
  malloc calloc realloc free reallocf memalign aligned_alloc posix_memalign valloc pvalloc
  _malloc_r _calloc_r _realloc_r _free_r _reallocf_r _memalign_r _valloc_r _pvalloc_r
  sbrk _sbrk _sbrk_r
  # operator new / new[]: plain, nothrow, aligned, aligned nothrow
  _Znwj _Znaj
  _ZnwjRKSt9nothrow_t _ZnajRKSt9nothrow_t
  _ZnwjSt11align_val_t _ZnajSt11align_val_t
  _ZnwjSt11align_val_tRKSt9nothrow_t _ZnajSt11align_val_tRKSt9nothrow_t
  # operator delete / delete[]: plain, sized, nothrow, aligned, sized aligned, aligned nothrow
  _ZdlPv _ZdaPv
  _ZdlPvj _ZdaPvj
  _ZdlPvRKSt9nothrow_t _ZdaPvRKSt9nothrow_t
  _ZdlPvSt11align_val_t _ZdaPvSt11align_val_t
  _ZdlPvjSt11align_val_t _ZdaPvjSt11align_val_t
  _ZdlPvSt11align_val_tRKSt9nothrow_t _ZdaPvSt11align_val_tRKSt9nothrow_t
  # throwing, catching and unwinding C++ exceptions (ARM EABI names included)
  __cxa_allocate_exception __cxa_free_exception
  __cxa_allocate_dependent_exception __cxa_free_dependent_exception
  __cxa_throw __cxa_rethrow __cxa_begin_catch __cxa_end_catch __cxa_end_cleanup
  __cxa_get_exception_ptr __cxa_current_exception_type __cxa_call_unexpected
  __cxa_bad_cast __cxa_bad_typeid __cxa_throw_bad_array_new_length
  __gxx_personality_v0 _Unwind_Resume _Unwind_RaiseException _Unwind_Resume_or_Rethrow
)
# Consequence for interfaces: a virtual destructor makes the compiler emit a
# deleting destructor that calls operator delete(void*, size_t) (_ZdlPvj), so
# the link fails even if nothing is ever heap-allocated. Give interfaces a
# protected non-virtual destructor (and make implementations final); that also
# satisfies -Wnon-virtual-dtor.
#
# Not banned on purpose: __aeabi_unwind_cpp_pr0/1/2. libgcc's own C helpers
# (e.g. __udivmoddi4 behind __aeabi_uldivmod) carry unwind tables that name
# them, so 64-bit division would stop linking; they unwind, they never allocate.

# Startup + vector table as an OBJECT library: its objects go straight into each
# image (an archive member nobody references would be dropped).
function(_mien_m4_ensure_startup)
  if(TARGET mien_m4_startup)
    return()
  endif()
  add_library(mien_m4_startup OBJECT ${MIEN_M4_STARTUP_SOURCE})
  target_link_libraries(mien_m4_startup PUBLIC mien_hal_baremetal PRIVATE mien_warnings)
endfunction()

function(mien_add_m4_image target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "EXCLUDE_FROM_ALL" "STACK_SIZE;FLASH_BUDGET;RAM_BUDGET" "SOURCES;LIBS")
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "mien_add_m4_image(${target}): unexpected arguments: ${arg_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT arg_SOURCES)
    message(FATAL_ERROR "mien_add_m4_image(${target}): SOURCES is required (one of them defines main)")
  endif()
  _mien_m4_ensure_startup()

  set(exclude "")
  if(arg_EXCLUDE_FROM_ALL)
    set(exclude EXCLUDE_FROM_ALL)
  endif()
  add_executable(${target} ${exclude} ${arg_SOURCES})
  set_target_properties(${target} PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${MIEN_M4_LINKER_SCRIPT})
  target_link_libraries(${target} PRIVATE mien_warnings mien_m4_startup ${arg_LIBS})

  set(wraps "")
  foreach(symbol IN LISTS MIEN_M4_BANNED_SYMBOLS)
    list(APPEND wraps "LINKER:--wrap=${symbol}")
  endforeach()
  set(stack "")
  if(arg_STACK_SIZE)
    set(stack "LINKER:--defsym=__stack_size=${arg_STACK_SIZE}")
  endif()
  if(arg_FLASH_BUDGET)
    list(APPEND stack "LINKER:--defsym=__flash_budget=${arg_FLASH_BUDGET}")
  endif()
  if(arg_RAM_BUDGET)
    list(APPEND stack "LINKER:--defsym=__ram_budget=${arg_RAM_BUDGET}")
  endif()
  # -nostartfiles: no crt0 (ours is startup.cpp), no crtbegin/crti. libc,
  # libstdc++ and libgcc stay on the line for memcpy, 64-bit division and
  # the like; without --specs=nosys/rdimon nothing provides syscalls, so code
  # that needs an OS fails to link too.
  target_link_options(${target} PRIVATE
    -nostartfiles
    -T${MIEN_M4_LINKER_SCRIPT}
    LINKER:--gc-sections
    # Warnings are errors here too; and flash must stay R-X (linker.ld).
    LINKER:--fatal-warnings
    LINKER:--warn-rwx-segments
    "LINKER:-Map=$<TARGET_FILE_DIR:${target}>/$<TARGET_FILE_BASE_NAME:${target}>.map"
    ${stack}
    ${wraps})
endfunction()

function(mien_add_qemu_test name image_target)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "EXPECTED_FILE;EXPECTED_STATUS;TIMEOUT" "ARGS")
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "mien_add_qemu_test(${name}): unexpected arguments: ${arg_UNPARSED_ARGUMENTS}")
  endif()
  set(timeout 60)
  if(arg_TIMEOUT)
    set(timeout ${arg_TIMEOUT})
  endif()
  set(command ${MIEN_M4_QEMU_RUNNER}
    --qemu ${MIEN_QEMU_SYSTEM_ARM} --machine ${MIEN_M4_QEMU_MACHINE} --timeout ${timeout})
  if(DEFINED arg_EXPECTED_STATUS)
    list(APPEND command --expect-status ${arg_EXPECTED_STATUS})
  endif()
  if(arg_EXPECTED_FILE)
    get_filename_component(expected ${arg_EXPECTED_FILE} ABSOLUTE BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
    list(APPEND command --expect-stdout ${expected})
  endif()
  foreach(word IN LISTS arg_ARGS)
    list(APPEND command --arg ${word})
  endforeach()
  add_test(NAME ${name} COMMAND ${command} $<TARGET_FILE:${image_target}>)
  # ctest's own limit is a backstop behind the runner's `timeout`.
  math(EXPR ctest_timeout "${timeout} + 30")
  set_tests_properties(${name} PROPERTIES TIMEOUT ${ctest_timeout} LABELS "m4;qemu")
endfunction()

function(mien_add_m4_link_ban_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;SYMBOLS;LIBS")
  if(arg_UNPARSED_ARGUMENTS OR NOT arg_SOURCES OR NOT arg_SYMBOLS)
    message(FATAL_ERROR "mien_add_m4_link_ban_test(${name} SOURCES ... SYMBOLS ... [LIBS ...])")
  endif()
  set(image ${name}_image)
  mien_add_m4_image(${image} EXCLUDE_FROM_ALL SOURCES ${arg_SOURCES} LIBS ${arg_LIBS})
  add_test(NAME ${name}
    COMMAND ${MIEN_M4_LINK_FAILURE_CHECK} ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR} ${image} ${arg_SYMBOLS})
  # These tests run the build tool in the build tree; two at once would race
  # on its logs, so they take turns.
  set_tests_properties(${name} PROPERTIES TIMEOUT 120 LABELS "m4;link-ban"
    RESOURCE_LOCK mien_build_tree)
endfunction()

# mien_add_cue_image(<target> SCRIPT <file> [TIMEOUT <s>])
#   The cue player (firmware/player, the mien_cue_player object library) with SCRIPT compiled into a cue by the
#   host `mien compile` and linked into flash; a test `<target>_matches_host`
#   runs it under qemu and compares its frame hash with the host's
#   `mien frames SCRIPT --format hash`. The cross build cannot run the
#   cross-compiled mien, so it takes the host's: MIEN_HOST_MIEN (default
#   build/host/bin/mien; scripts/test builds it first).
set(MIEN_HOST_MIEN "${CMAKE_SOURCE_DIR}/build/host/bin/mien" CACHE FILEPATH
    "the host mien that compiles scripts into the cues bare-metal images embed")
set(MIEN_PLAYER_FLASH_BUDGET 65536)  # <= 64 KiB flash: the smallest Cortex-M4 parts we target
set(MIEN_PLAYER_RAM_BUDGET 24576)    # <= 24 KiB RAM, stack included
set(MIEN_PLAYER_STACK 4096)

function(mien_add_cue_image target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "SCRIPT;TIMEOUT" "")
  if(NOT arg_SCRIPT)
    message(FATAL_ERROR "mien_add_cue_image(${target} SCRIPT <file>)")
  endif()
  if(NOT EXISTS "${MIEN_HOST_MIEN}")
    message(FATAL_ERROR "mien_add_cue_image: no host mien at ${MIEN_HOST_MIEN}. The bare-metal images embed "
      "cues compiled by the host mien: build it first (cmake --preset host && cmake --build --preset host "
      "--target mien; scripts/test does this) or pass -DMIEN_HOST_MIEN=/path/to/mien.")
  endif()
  get_filename_component(script ${arg_SCRIPT} ABSOLUTE BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
  set(cue ${CMAKE_CURRENT_BINARY_DIR}/${target}.cue)
  set(asm ${CMAKE_CURRENT_BINARY_DIR}/${target}_cue.S)
  add_custom_command(OUTPUT ${cue}
    COMMAND ${MIEN_HOST_MIEN} compile ${script} -o ${cue}
    DEPENDS ${script} ${MIEN_HOST_MIEN}
    COMMENT "mien compile ${arg_SCRIPT} -> ${target}.cue" VERBATIM)
  # The cue's bytes in flash (.rodata), between two symbols the player reads.
  file(WRITE ${asm}
    "  .section .rodata.mien_cue, \"a\"\n  .balign 4\n  .global mien_cue_start\nmien_cue_start:\n"
    "  .incbin \"${cue}\"\n  .global mien_cue_end\nmien_cue_end:\n")
  set_source_files_properties(${asm} PROPERTIES OBJECT_DEPENDS ${cue})
  mien_add_m4_image(${target} SOURCES ${asm}
    LIBS mien_cue_player mien_cue mien_firmware_loop mien_engine mien_hal_baremetal
    STACK_SIZE ${MIEN_PLAYER_STACK} FLASH_BUDGET ${MIEN_PLAYER_FLASH_BUDGET} RAM_BUDGET ${MIEN_PLAYER_RAM_BUDGET})
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND bash ${MIEN_COMMON_BOARD_DIR}/footprint.sh $<TARGET_FILE:${target}>
    VERBATIM)
  set(timeout 120)
  if(arg_TIMEOUT)
    set(timeout ${arg_TIMEOUT})
  endif()
  add_test(NAME ${target}_matches_host
    COMMAND bash ${MIEN_COMMON_BOARD_DIR}/check-cue-image.sh
      --qemu ${MIEN_QEMU_SYSTEM_ARM} --machine ${MIEN_M4_QEMU_MACHINE} --timeout ${timeout}
      --mien ${MIEN_HOST_MIEN} --script ${script} $<TARGET_FILE:${target}>)
  math(EXPR ctest_timeout "${timeout} + 30")
  set_tests_properties(${target}_matches_host PROPERTIES TIMEOUT ${ctest_timeout} LABELS "m4;qemu;cue")
endfunction()
