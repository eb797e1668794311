# Golden-output regression: the CSV differ (and, with the pipeline, the golden run itself).
add_library(dodge_golden_support STATIC csv_compare.cpp)
target_include_directories(dodge_golden_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)

dodge_add_catch_test(NAME test_golden_support SOURCES test_csv_compare.cpp
  LIBS dodge_golden_support LABELS unit)
