# Bare-metal backend: Arm semihosting text + exit status for test images under
# qemu-system-arm, and printf-free number formatting. Freestanding: no heap,
# no exceptions, no newlib stdio.
if(NOT MIEN_BAREMETAL)
  return()
endif()

add_library(mien_hal_baremetal STATIC src/semihosting.cpp)
target_include_directories(mien_hal_baremetal PUBLIC include)
target_compile_options(mien_hal_baremetal PRIVATE ${MIEN_WARNINGS})
