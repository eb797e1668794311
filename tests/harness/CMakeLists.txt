# Tests of the host harness: the sim world and plant (every build, also aarch64 under qemu) and
# the host tools (OpenCV; host builds only).
if(TARGET dodge_world)
  dodge_add_catch_test(NAME test_world
    SOURCES
      test_plant.cpp
      test_separation.cpp
      test_walker_estimator.cpp
      test_scenario.cpp
    LIBS dodge_world
    LABELS unit property)
endif()
