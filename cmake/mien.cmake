# Build rules every mien target follows, as interface targets and helpers:
#
#   mien_warnings      warnings are errors in the project's own code. Every
#                      library and executable links it (PRIVATE): the check at
#                      the end of the top-level CMakeLists refuses one that
#                      does not.
#   mien_freestanding  the engine's rules: no exceptions, no RTTI, no guarded
#                      statics, and no float promotion or conversion that could
#                      pull floating point into the tick path (the Cortex-M4
#                      test engine.m4_no_floating_point checks the result).
#   mien_add_test()    a GoogleTest executable with its discovered tests (tests/).
#   mien_check_targets() the check above.
#   mien_precompile()  precompiled headers for a target (MIEN_PCH).

add_library(mien_warnings INTERFACE)
target_compile_options(mien_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:C,CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wcast-align -Werror>
  $<$<COMPILE_LANGUAGE:CXX>:-Wnon-virtual-dtor -Wold-style-cast>)

add_library(mien_freestanding INTERFACE)
target_compile_options(mien_freestanding INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti -fno-threadsafe-statics -Wdouble-promotion -Wfloat-conversion>)

# Precompiled headers: GoogleTest in every test source parsed once per
# target instead of once per source (docs/performance.md, "CI time"). Off by
# default: with the header precompiled, GCC 12 at -O2 reports a false
# -Warray-bounds in std::string's copy (auto_signals_test.cpp), which
# -Werror turns into a failed build; and ccache caches such a source only
# with sloppiness pch_defines,time_macros. -DMIEN_PCH=ON to try it.
option(MIEN_PCH "precompiled headers for GoogleTest in the tests" OFF)

# mien_precompile(<target> <header>...) or mien_precompile(<target> REUSE_FROM <other>):
# target_precompile_headers when MIEN_PCH is on, nothing otherwise (every
# source still includes what it uses, so both builds compile).
function(mien_precompile target)
  if(NOT MIEN_PCH)
    return()
  endif()
  if(ARGV1 STREQUAL "REUSE_FROM")
    target_precompile_headers(${target} REUSE_FROM ${ARGV2})
  else()
    target_precompile_headers(${target} PRIVATE ${ARGN})
  endif()
endfunction()

# The order ctest starts tests in with -j2: by falling COST, else as defined,
# and a clean clone has no timings of earlier runs. The suites of tens of
# seconds (cli.*, the golden examples, the soak) get their seconds in the
# slowest preset (host-asan or rpi-arm64 under qemu), so they start first and
# the hundreds of short tests fill the other job; one of them started last
# kept one core idle for up to half a minute (docs/performance.md, "CI time").
# mien_test_cost(<test> <seconds> [<test> <seconds>]...): tests of this folder.
function(mien_test_cost)
  set(args ${ARGN})
  while(args)
    list(POP_FRONT args name seconds)
    set_tests_properties(${name} PROPERTIES COST ${seconds})
  endwhile()
endfunction()

# mien_discovered_test_cost(<test> <seconds>): the same for a test that
# gtest_discover_tests (PRE_TEST) adds at ctest time: set after the folder's
# discovery scripts have run (TEST_INCLUDE_FILES run in order).
function(mien_discovered_test_cost name seconds)
  string(MAKE_C_IDENTIFIER ${name} id)
  set(file ${CMAKE_CURRENT_BINARY_DIR}/cost_${id}.cmake)
  file(WRITE ${file} "set_tests_properties(${name} PROPERTIES COST ${seconds})\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${file})
endfunction()

# Every target defined in DIR and below that builds code, as "name|dir" pairs.
function(_mien_collect_targets dir out)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  set(found "")
  foreach(t IN LISTS targets)
    get_target_property(type ${t} TYPE)
    if(type MATCHES "^(STATIC_LIBRARY|SHARED_LIBRARY|MODULE_LIBRARY|OBJECT_LIBRARY|EXECUTABLE)$")
      list(APPEND found ${t})
    endif()
  endforeach()
  foreach(d IN LISTS subdirs)
    _mien_collect_targets(${d} sub)
    list(APPEND found ${sub})
  endforeach()
  set(${out} ${found} PARENT_SCOPE)
endfunction()

# Fails the configure step for a target that builds code without mien_warnings.
function(mien_check_targets)
  _mien_collect_targets(${CMAKE_SOURCE_DIR} all)
  set(missing "")
  foreach(t IN LISTS all)
    get_target_property(libs ${t} LINK_LIBRARIES)
    if(NOT libs OR NOT "mien_warnings" IN_LIST libs)
      list(APPEND missing ${t})
    endif()
  endforeach()
  if(missing)
    list(JOIN missing ", " names)
    message(FATAL_ERROR "these targets do not link mien_warnings (add `target_link_libraries(<t> PRIVATE mien_warnings)`, "
                        "or use mien_add_test() for a test): ${names}")
  endif()
endfunction()

# mien_add_test(<target> PREFIX <area.> SOURCES <src>... [LIBS <lib>...]
#               [INCLUDES <dir>...] [DEFINITIONS <def>...] [DISCOVERY_TIMEOUT <s>]
#               [PROPERTIES <prop> <value>...])
# A GoogleTest executable: warnings as errors, the test binaries' fatal hook
# (mien_test_fatal_hook), gtest_main, and its tests discovered at test time
# (PRE_TEST: a cross build runs them under the emulator, never at build time)
# with their names prefixed by PREFIX.
function(mien_add_test target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "PREFIX;DISCOVERY_TIMEOUT" "SOURCES;LIBS;INCLUDES;DEFINITIONS;PROPERTIES")
  if(arg_UNPARSED_ARGUMENTS OR NOT arg_SOURCES OR NOT arg_PREFIX)
    message(FATAL_ERROR "mien_add_test(${target}): needs PREFIX and SOURCES; unexpected: ${arg_UNPARSED_ARGUMENTS}")
  endif()
  add_executable(${target} ${arg_SOURCES})
  target_link_libraries(${target} PRIVATE mien_warnings mien_test_fatal_hook ${arg_LIBS} GTest::gtest_main)
  mien_precompile(${target} REUSE_FROM mien_test_pch)  # GoogleTest, once per preset (tests/CMakeLists.txt)
  if(arg_INCLUDES)
    target_include_directories(${target} PRIVATE ${arg_INCLUDES})
  endif()
  if(arg_DEFINITIONS)
    target_compile_definitions(${target} PRIVATE ${arg_DEFINITIONS})
  endif()
  if(NOT arg_DISCOVERY_TIMEOUT)
    set(arg_DISCOVERY_TIMEOUT 60)  # seconds: discovery under qemu-aarch64 is slow
  endif()
  set(properties "")
  if(arg_PROPERTIES)
    set(properties PROPERTIES ${arg_PROPERTIES})
  endif()
  # A DISABLED_ test is a benchmark run by hand (docs/performance.md gives
  # its --gtest_also_run_disabled_tests command): ctest does not list it, so
  # no run shows it as "Not Run".
  gtest_discover_tests(${target} DISCOVERY_MODE PRE_TEST TEST_PREFIX "${arg_PREFIX}" TEST_FILTER "-*DISABLED_*"
                       DISCOVERY_TIMEOUT ${arg_DISCOVERY_TIMEOUT} ${properties})
endfunction()
