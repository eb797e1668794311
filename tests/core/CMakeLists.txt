dodge_add_catch_test(NAME test_core
  SOURCES
    test_fixed_vector.cpp
    test_erfinv.cpp
    test_angles_rotation.cpp
    test_symmetric.cpp
    test_validate.cpp
    test_param_table.cpp
    test_status.cpp
    test_support_selftest.cpp
  LABELS unit property)
