dodge_add_catch_test(NAME test_plan
  SOURCES
    plan_test_support.cpp
    test_discretization.cpp
    test_chance_constraint.cpp
    test_static_constraint.cpp
    test_braking_constraint.cpp
    test_condensing.cpp
    test_qp_layout.cpp
    test_warm_start.cpp
    test_cc_mpc.cpp
    test_yaw_reference.cpp
    test_stage_cost.cpp
  LABELS unit property)

# Closed loops on the simulator's plant (dodge_world, pure C++).
if(TARGET dodge_world)
  dodge_add_catch_test(NAME test_plan_closed_loop
    SOURCES
      plan_test_support.cpp
      closed_loop.cpp
      test_closed_loop.cpp
    LIBS dodge_world
    LABELS unit slow)
endif()

# Against Ipopt (host only, test-only dependency): skipped where pkg-config finds no ipopt, and in
# the sanitizer build: a numerical cross-check of code paths the other plan tests already run
# under ASan there, which took 150 s of the suite's 20 minutes.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND AND NOT CMAKE_CROSSCOMPILING AND NOT DODGE_SANITIZE)
  pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
endif()
# TARGET, not IPOPT_FOUND: pkg-config caches IPOPT_FOUND globally (tests/qp may have set it),
# while the imported target exists only where this directory created it.
if(TARGET PkgConfig::IPOPT)
  dodge_add_catch_test(NAME test_plan_ipopt
    SOURCES plan_test_support.cpp test_ipopt_crosscheck.cpp
    LIBS PkgConfig::IPOPT
    LABELS unit slow)
else()
  message(STATUS "ipopt not found: the MPC's Ipopt cross-check is not built")
endif()
