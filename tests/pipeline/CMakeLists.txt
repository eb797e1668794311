dodge_add_catch_test(NAME test_pipeline
  SOURCES test_pipeline.cpp ../plan/plan_test_support.cpp
  LABELS unit slow)
