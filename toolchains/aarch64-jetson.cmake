# Cross build for NVIDIA Jetson (aarch64) with Debian's g++-aarch64-linux-gnu.
#   DODGE_JETSON_CPU: cortex-a57 (TX2, Nano; default) or cortex-a78ae (Orin).
# Executables are linked statically so they run on any Jetson Linux whatever its glibc;
# ctest runs them here through qemu-aarch64.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
# Debian multiarch: arm64 libraries (e.g. libbenchmark-dev:arm64) live in /usr/lib/aarch64-linux-gnu,
# headers in /usr/include; the cross C library in /usr/aarch64-linux-gnu.
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)

set(DODGE_JETSON_CPU "cortex-a57" CACHE STRING "Jetson CPU: cortex-a57 (TX2/Nano) or cortex-a78ae (Orin)")
set_property(CACHE DODGE_JETSON_CPU PROPERTY STRINGS cortex-a57 cortex-a78ae)
# -fno-tree-loop-vectorize: Debian's aarch64 g++ 12.2 dies with an internal compiler error
# ("in vect_transform_reduction, at tree-vect-loop.cc:7457") auto-vectorising the QP solver's
# fmax reductions at -O2/-O3. Eigen's own NEON code is explicit and not affected; only GCC's
# loop auto-vectoriser is switched off (SLP vectorisation stays on).
set(CMAKE_C_FLAGS_INIT "-mcpu=${DODGE_JETSON_CPU} -fno-tree-loop-vectorize")
set(CMAKE_CXX_FLAGS_INIT "-mcpu=${DODGE_JETSON_CPU} -fno-tree-loop-vectorize")

set(DODGE_STATIC_EXECUTABLES ON CACHE BOOL "Link executables statically" FORCE)
set(CMAKE_CROSSCOMPILING_EMULATOR "qemu-aarch64;-L;/usr/aarch64-linux-gnu" CACHE STRING "" FORCE)
