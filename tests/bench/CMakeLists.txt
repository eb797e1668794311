if(TARGET dodge_budget_support)
  dodge_add_catch_test(NAME test_bench_support SOURCES test_budget_support.cpp
    LIBS dodge_budget_support LABELS unit)
endif()
