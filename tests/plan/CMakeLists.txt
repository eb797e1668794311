dodge_add_catch_test(NAME test_plan
  SOURCES
    plan_test_support.cpp
    test_discretization.cpp
    test_chance_constraint.cpp
    test_condensing.cpp
  LABELS unit property)
