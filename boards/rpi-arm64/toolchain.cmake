# aarch64-linux-gnu cross build (Debian crossbuild-essential-arm64); tests and
# the CLI run under qemu-user with the multiarch sysroot.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig)
# Run against the multiarch arm64 libraries (libc6:arm64, libstdc++6:arm64),
# not the cross sysroot: with the cross glibc (2.36-8cross1) every
# pthread_create hangs under qemu-aarch64 7.2, and espeak-ng starts a thread.
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64;-L;/)
