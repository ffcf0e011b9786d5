# Cortex-M4F bare metal: mps2-an386 as qemu-system-arm models it. The engine is
# built freestanding and its tests run as bare-metal images under qemu, with
# semihosting for output and exit status (hal/baremetal).
#
# Public functions (available after this file is included):
#
#   mien_add_m4_image(<target>
#       SOURCES <file>...            # the image's own sources (at least one, with main)
#       [LIBS <lib>...]              # libraries to link (e.g. mien_engine)
#       [STACK_SIZE <bytes>]         # default 64 KiB (linker.ld)
#       [EXCLUDE_FROM_ALL])
#     -> ELF ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/<target>.elf and <target>.map,
#        linked with linker.ld + startup.cpp + mien_hal_baremetal. The link
#        fails if anything needs the heap or C++ exception support.
#
#   mien_add_qemu_test(<test-name> <image-target>
#       [EXPECTED_FILE <file>]       # semihosted stdout must equal it byte for byte
#       [EXPECTED_STATUS <n>]        # qemu exit status (default 0 = main returned 0)
#       [TIMEOUT <seconds>])         # default 60; qemu is killed after it
#
#   mien_add_m4_link_ban_test(<test-name>
#       SOURCES <file>...            # an image that must NOT link
#       SYMBOLS <symbol>...          # banned symbols its link error must name
#       [LIBS <lib>...])
#     -> an EXCLUDE_FROM_ALL image plus a test that builds it and passes only
#        if the build fails with "undefined reference to `__wrap_<symbol>'"
#        for every listed symbol.
set(MIEN_BAREMETAL ON)

set(MIEN_M4_BOARD_DIR ${CMAKE_CURRENT_LIST_DIR})
set(MIEN_M4_LINKER_SCRIPT ${MIEN_M4_BOARD_DIR}/linker.ld)
set(MIEN_M4_STARTUP_SOURCE ${MIEN_M4_BOARD_DIR}/startup.cpp)
set(MIEN_M4_QEMU_RUNNER ${MIEN_M4_BOARD_DIR}/run-qemu.sh)
set(MIEN_M4_LINK_FAILURE_CHECK ${MIEN_M4_BOARD_DIR}/expect-link-failure.sh)
set(MIEN_M4_QEMU_MACHINE mps2-an386)
find_program(MIEN_QEMU_SYSTEM_ARM qemu-system-arm)
if(NOT MIEN_QEMU_SYSTEM_ARM)
  message(WARNING "qemu-system-arm not found: the cortex-m4 qemu tests will fail")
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
  target_link_libraries(mien_m4_startup PUBLIC mien_hal_baremetal)
  # MIEN_WARNINGS: the top level sets it before any image can be declared.
  target_compile_options(mien_m4_startup PRIVATE ${MIEN_WARNINGS})
endfunction()

function(mien_add_m4_image target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "EXCLUDE_FROM_ALL" "STACK_SIZE" "SOURCES;LIBS")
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
  target_link_libraries(${target} PRIVATE mien_m4_startup ${arg_LIBS})

  set(wraps "")
  foreach(symbol IN LISTS MIEN_M4_BANNED_SYMBOLS)
    list(APPEND wraps "LINKER:--wrap=${symbol}")
  endforeach()
  set(stack "")
  if(arg_STACK_SIZE)
    set(stack "LINKER:--defsym=__stack_size=${arg_STACK_SIZE}")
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
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "EXPECTED_FILE;EXPECTED_STATUS;TIMEOUT" "")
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

# The board's own tests (smoke image, exit status, fault report, link bans)
# are in tests.cmake, included once the top-level CMakeLists has finished:
# they need MIEN_WARNINGS, hal/ and enable_testing(), which come after this
# file. (A deferred call may include() but not add_subdirectory().)
if(MIEN_TESTS)
  cmake_language(DEFER CALL include ${MIEN_M4_BOARD_DIR}/tests.cmake)
endif()
