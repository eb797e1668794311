cmake_minimum_required(VERSION 3.25)
project(dodge VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(DODGE_BUILD_TESTS "Build the Catch2 test suites" ON)
option(DODGE_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(DODGE_BUILD_HOST_TOOLS "Build the harness (needs OpenCV)" ON)
option(DODGE_BUILD_JETSON_PORT "Build port_jetson (Bebop link, executive)" ON)
option(DODGE_EIGEN_NO_MALLOC "Define EIGEN_RUNTIME_NO_MALLOC so tests can forbid Eigen heap use" ON)
option(DODGE_STATIC_EXECUTABLES "Link executables statically (the jetson toolchain turns this on)" OFF)
option(DODGE_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(DODGE_PRECOMPILED_HEADERS "Precompile Eigen (core) and Catch2 + Eigen (tests): ~1 s less per file" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Same floating-point contraction rules on x86-64 and aarch64: no fused multiply-add
# unless written, so host and Jetson builds agree as closely as libm allows.
add_compile_options(-ffp-contract=off)
if(DODGE_EIGEN_NO_MALLOC)
  # Must be the same in every translation unit that includes Eigen (ODR).
  add_compile_definitions(EIGEN_RUNTIME_NO_MALLOC)
endif()
if(DODGE_SANITIZE)
  # Without the alignment and null checks of UBSan: they instrument every Eigen coefficient
  # access and made the Eigen-heavy files 2-4x slower to compile (cc_mpc.cpp 56 s -> 26 s).
  # Nothing is lost: a misaligned Eigen object trips Eigen's own assertion in this Debug build,
  # and a null dereference is a SEGV that ASan reports with its stack.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=alignment,null
                      -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(DODGE_STATIC_EXECUTABLES)
  # Static executables: find_library must pick the .a archives (libpng, zlib), not the .so.
  # (Set here, not in the toolchain file: the platform module resets it after the toolchain.)
  set(CMAKE_FIND_LIBRARY_SUFFIXES .a)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# dodge_executable(NAME SOURCES...): an executable that is statically linked where the
# toolchain asks for it (Jetson: runs on any Jetson Linux whatever its glibc).
function(dodge_static_link target)
  if(DODGE_STATIC_EXECUTABLES)
    target_link_options(${target} PRIVATE -static)
  endif()
endfunction()

# add_optional_subdirectory(DIR): folders fill in as their issues land.
function(add_optional_subdirectory dir)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endfunction()

add_subdirectory(core)
# The renderer and the sim world (port_host/sim) are pure C++ without OpenCV: tests and
# benchmarks use them on the Jetson build too. Only the harness needs OpenCV.
add_optional_subdirectory(port_host/sim)
# Parameter and scenario YAML (yaml-cpp, no OpenCV): shared by the host tools and the Jetson port.
add_optional_subdirectory(port_host/params)
# The simulated world: scenarios, walkers, the 1 kHz plant, the estimator's noise (no OpenCV).
add_optional_subdirectory(port_host/world)
# 16-bit PNG depth frames through libpng (no OpenCV): golden inputs and the Jetson replay source.
add_optional_subdirectory(port_host/png16)
# Depth sequences on disk, pose tracks, CSV logs (libpng + yaml-cpp, no OpenCV): the Jetson build's
# replay source, dodge-log-export and dodge-budget read recordings through it too.
add_optional_subdirectory(port_host)
if(DODGE_BUILD_HOST_TOOLS)
  add_optional_subdirectory(harness)
endif()
if(DODGE_BUILD_JETSON_PORT)
  add_optional_subdirectory(port_jetson)
endif()
if(DODGE_BUILD_BENCH)
  add_optional_subdirectory(bench)
endif()
if(DODGE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
