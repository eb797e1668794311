dodge_add_catch_test(NAME test_track
  SOURCES
    test_tracker_single.cpp
    test_prediction.cpp
    test_tracker_scenarios.cpp
  LABELS unit property slow)
