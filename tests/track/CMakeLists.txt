dodge_add_catch_test(NAME test_track
  SOURCES
    test_tracker_single.cpp
  LABELS unit property slow)
