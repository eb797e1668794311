# Catch2 v2 (Debian's catch2 package, header only).
find_package(Catch2 2 REQUIRED)

# One compiled Catch2 main for every test executable (it is slow to compile).
add_library(dodge_catch_main STATIC support/catch_main.cpp)
target_link_libraries(dodge_catch_main PUBLIC Catch2::Catch2)
# Catch2's runner is not under test: no optimisation, debug info or sanitizers for it (it took
# 100 s to compile with ASan + UBSan at -O1 -g). Sanitized tests link an uninstrumented runner.
target_compile_options(dodge_catch_main PRIVATE -O0 -g0 $<$<BOOL:${DODGE_SANITIZE}>:-fno-sanitize=all>)

# Allocation counter and determinism helper. An OBJECT library, so the replacement global
# operator new and the malloc wrappers are always linked, whether or not a test names them.
add_library(dodge_test_support OBJECT support/allocation_counter.cpp support/symmetric_eigenvalues.cpp)
target_include_directories(dodge_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dodge_test_support PUBLIC Catch2::Catch2 Eigen3::Eigen)
if(DODGE_PRECOMPILED_HEADERS)
  # Catch2 and Eigen parsed once per build instead of once per test file (~1 s each, ~40 files,
  # three builds in scripts/test). Built with this target's flags; the test executables reuse it
  # (their flags are the same but for warnings, which a precompiled header does not depend on).
  target_precompile_headers(dodge_test_support PRIVATE
    <catch2/catch.hpp> <Eigen/Dense> <algorithm> <cmath> <cstdint> <random> <string> <vector>)
endif()
target_link_options(dodge_test_support INTERFACE
  -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc -Wl,--wrap=free
  -Wl,--wrap=aligned_alloc -Wl,--wrap=posix_memalign)

# dodge_add_catch_test(NAME <exe> SOURCES <files...> [LIBS <targets...>] [NO_UNITY]
#                      [LABELS <unit|property|golden|slow ...>] [TIMEOUT <s>])
# Builds one test executable and registers one ctest entry per label: each entry runs the test
# cases carrying that Catch2 tag ([unit] is every visible case without [property], [golden] or [slow]),
# so every case runs exactly once and `ctest -L property` selects what it says.
set(DODGE_TEST_UNITY_BATCH 4 CACHE STRING "Test files per unity-build batch (0: all of an executable's files in one)")
function(dodge_add_catch_test)
  cmake_parse_arguments(T "NO_UNITY" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 900)
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  # Unity build: a test executable's files compiled together, a few at a time, so that Catch2's
  # and Eigen's headers are parsed once per batch instead of once per file (~2.8 s of CPU each).
  # NO_UNITY: files that define the same names at file scope (each QP test file its own kN, kM).
  if(NOT T_NO_UNITY)
    set_target_properties(${T_NAME} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${DODGE_TEST_UNITY_BATCH})
  endif()
  target_link_libraries(${T_NAME} PRIVATE dodge_test_support dodge_catch_main dodge::core ${T_LIBS})
  if(DODGE_PRECOMPILED_HEADERS)
    target_precompile_headers(${T_NAME} REUSE_FROM dodge_test_support)
  endif()
  target_compile_options(${T_NAME} PRIVATE -Wall -Wextra -Werror)
  dodge_static_link(${T_NAME})
  foreach(label IN LISTS T_LABELS)
    if(label STREQUAL "unit")
      # "~[.]": an exclusion-only spec would also match hidden ([.]) test cases.
      set(spec "~[.]~[property]~[golden]~[slow]")
    elseif(label STREQUAL "property")
      set(spec "[property]~[slow]")
    else()
      set(spec "[${label}]")
    endif()
    add_test(NAME ${T_NAME}.${label} COMMAND ${T_NAME} "${spec}")
    set_tests_properties(${T_NAME}.${label} PROPERTIES LABELS ${label} TIMEOUT ${T_TIMEOUT}
      ENVIRONMENT "DODGE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
endfunction()

add_subdirectory(core)
# Each component's suite, as it lands.
foreach(area detect track map qp plan pipeline sim png16 harness jetson golden bench docs)
  if(area STREQUAL "jetson" AND NOT DODGE_BUILD_JETSON_PORT)
    continue()  # its suites test port_jetson's targets
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
