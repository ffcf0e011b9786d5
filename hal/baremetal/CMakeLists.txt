# Bare-metal backend: Arm semihosting text + exit status for images under
# qemu-system-arm, printf-free number formatting, the SysTick clock (and the
# DWT cycle counter), stack painting. Freestanding: no heap, no exceptions,
# no newlib stdio.
if(NOT MIEN_BAREMETAL)
  return()
endif()

add_library(mien_hal_baremetal STATIC src/semihosting.cpp src/systick_clock.cpp src/stack_usage.cpp)
target_include_directories(mien_hal_baremetal PUBLIC include)
target_link_libraries(mien_hal_baremetal PUBLIC mien_hal PRIVATE mien_warnings)
