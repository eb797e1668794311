dodge_add_catch_test(NAME test_pipeline
  SOURCES test_pipeline.cpp
  LABELS unit slow)
