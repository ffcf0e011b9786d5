# mien: fixed-point facial-animation engine (Bui, Heylen & Nijholt) — top level.
# The board decides what is built: hosted boards get the front-end, CLI and
# tests; bare-metal boards get the freestanding engine and its test images.
cmake_minimum_required(VERSION 3.25)
project(mien VERSION 0.1.0 LANGUAGES C CXX ASM)

set(MIEN_BOARD "sim" CACHE STRING "board folder under boards/ (sim, rpi-arm64, mps2-an386)")
option(MIEN_TESTS "build the test suites" ON)
option(MIEN_BENCH "build the Google Benchmark targets (hosted only)" OFF)
option(MIEN_FULL_TESTS "build every test (OFF: only what the determinism checks need)" ON)
option(MIEN_SANITIZE "build with ASan + UBSan" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

set(MIEN_BOARD_DIR ${CMAKE_SOURCE_DIR}/boards/${MIEN_BOARD})
if(NOT EXISTS ${MIEN_BOARD_DIR}/board.cmake)
  message(FATAL_ERROR "MIEN_BOARD=${MIEN_BOARD}: no boards/${MIEN_BOARD}/board.cmake")
endif()
# Sets MIEN_BAREMETAL (ON/OFF) and whatever the board needs.
include(${MIEN_BOARD_DIR}/board.cmake)

# mien_warnings, mien_freestanding, mien_add_test() and the check that every
# target links mien_warnings (run at the very end, after the board's deferred
# test images).
include(cmake/mien.cmake)
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL mien_check_targets)

if(MIEN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

enable_testing()

add_subdirectory(engine)
add_subdirectory(hal)
if(NOT MIEN_BAREMETAL)
  add_subdirectory(sim)  # before firmware/: the CLI's render, plot and play use it
endif()
add_subdirectory(firmware)
if(MIEN_TESTS)
  add_subdirectory(tests)
endif()
