# mps2-an386: Arm's Cortex-M4F FPGA image as qemu-system-arm models it
# (25 MHz, SSRAM for code and data, SysTick, semihosting for the console and
# exit status). The CPU support and the image/test functions are shared with
# any other arm-none-eabi board (boards/common/arm-none-eabi.cmake); this
# board adds its linker script, startup (vector table) and board.toml.
set(MIEN_M4_BOARD_DIR ${CMAKE_CURRENT_LIST_DIR})
set(MIEN_M4_LINKER_SCRIPT ${MIEN_M4_BOARD_DIR}/linker.ld)
set(MIEN_M4_STARTUP_SOURCE ${MIEN_M4_BOARD_DIR}/startup.cpp)
set(MIEN_M4_QEMU_MACHINE mps2-an386)
set(MIEN_M4_CPU_HZ 25000000)  # the SysTick clock backend counts at this rate
include(${CMAKE_CURRENT_LIST_DIR}/../common/arm-none-eabi.cmake)

# The board's own tests (smoke image, exit status, fault report, link bans)
# are in tests.cmake, included once the top-level CMakeLists has finished:
# they need hal/ and enable_testing(), which come after this
# file. (A deferred call may include() but not add_subdirectory().)
if(MIEN_TESTS)
  cmake_language(DEFER CALL include ${MIEN_M4_BOARD_DIR}/tests.cmake)
endif()
