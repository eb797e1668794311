# The QP solver's tests. The MPC-shaped QP generator and the .qp reader live with the QP benchmark
# programs (bench/qp_bench) and are compiled in here too.
set(QP_BENCH_DIR ${PROJECT_SOURCE_DIR}/bench/qp_bench)
include(${QP_BENCH_DIR}/mpc_like_qp.cmake)
# The tests' QpSolver size, compiled once for test_qp and test_qp_ipopt (qp_test_instance.hpp).
add_library(dodge_qp_test_instance STATIC qp_test_instance.cpp)
target_link_libraries(dodge_qp_test_instance PUBLIC dodge::core)
dodge_add_catch_test(NAME test_qp
  SOURCES
    test_qp_random.cpp
    test_qp_warm_start.cpp
    test_qp_maros_meszaros.cpp
    test_qp_robustness.cpp
    test_qp_factor.cpp
    ${QP_BENCH_DIR}/qp_file.cpp
  LIBS dodge_qp_test_instance dodge_qp_mpc_like
  LABELS unit property slow
  NO_UNITY)
target_include_directories(test_qp PRIVATE ${QP_BENCH_DIR})
target_compile_definitions(test_qp PRIVATE DODGE_QP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Cross-check against Ipopt, where pkg-config finds it (the host Release build: not the aarch64
# build, and not the sanitizer build, where it would only repeat a numerical comparison whose
# code paths test_qp already runs under ASan).
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
endif()
if(IPOPT_FOUND AND NOT CMAKE_CROSSCOMPILING AND NOT DODGE_SANITIZE)
  dodge_add_catch_test(NAME test_qp_ipopt
    SOURCES test_qp_ipopt.cpp
    LIBS PkgConfig::IPOPT dodge_qp_test_instance
    LABELS unit property)
else()
  message(STATUS "QP: Ipopt not found (or cross-compiling, or sanitizing): the Ipopt cross-check is left out")
endif()
