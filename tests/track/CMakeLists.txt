dodge_add_catch_test(NAME test_track
  SOURCES
    test_kalman.cpp
    test_assignment.cpp
    test_lifecycle_fov.cpp
    test_tracker_single.cpp
    test_prediction.cpp
    test_tracker_scenarios.cpp
    test_tracker_resources.cpp
    test_cut_manoeuvre.cpp
  LABELS unit property slow)
