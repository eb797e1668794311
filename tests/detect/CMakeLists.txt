if(TARGET dodge_sim)
  dodge_add_catch_test(NAME test_detect
    SOURCES
      test_detector_accuracy.cpp
      test_detector_scenes.cpp
      test_detector_inputs.cpp
      test_detect_parts.cpp
      test_detector_choices.cpp
    LIBS dodge_sim
    LABELS unit property slow)
endif()
