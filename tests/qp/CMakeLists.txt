# The QP solver's tests. Ipopt (an independent interior-point solver) is a test-only reference,
# found with pkg-config; the aarch64 build has none, and the cross-check is then left out.
dodge_add_catch_test(NAME test_qp
  SOURCES
    test_qp_random.cpp
    test_qp_warm_start.cpp
  LABELS unit property slow)
# The MPC-shaped QP generator and the .qp file reader live with the QP benchmark programs.
target_include_directories(test_qp PRIVATE ${PROJECT_SOURCE_DIR}/bench/qp_bench)
