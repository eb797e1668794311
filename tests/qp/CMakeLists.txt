# The QP solver's tests. Ipopt (an independent interior-point solver) is a test-only reference,
# found with pkg-config; the aarch64 build has none, and the cross-check is then left out.
dodge_add_catch_test(NAME test_qp
  SOURCES
    test_qp_random.cpp
  LABELS unit property slow)
