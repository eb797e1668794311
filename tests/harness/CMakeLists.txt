# Tests of the host harness: the sim world and plant (every build, also aarch64 under qemu) and
# the host tools (OpenCV; host builds only).
if(TARGET dodge_world)
  dodge_add_catch_test(NAME test_world
    SOURCES
      test_plant.cpp
      test_separation.cpp
      test_walker_estimator.cpp
      test_scenario.cpp
      test_scenario_reachability.cpp
    LIBS dodge_world
    LABELS unit property)
endif()
# test_port_host writes its bad-input images with OpenCV: host builds only. dodge::opencv, not
# find_package(OpenCV): Debian ships OpenCV's cmake config only in libopencv-dev, which
# scripts/setup does not install (harness/cmake/opencv_modules.cmake says why).
if(TARGET dodge_port_host AND DODGE_BUILD_HOST_TOOLS)
  include(${PROJECT_SOURCE_DIR}/harness/cmake/opencv_modules.cmake)
  dodge_add_catch_test(NAME test_port_host
    SOURCES test_depth_sequence.cpp test_state_from_poses.cpp test_progress_line.cpp
    LIBS dodge_port_host dodge::opencv
    LABELS unit)
endif()
if(TARGET dodge_harness)
  dodge_add_catch_test(NAME test_harness
    SOURCES test_summary.cpp test_wall_collisions.cpp
    LIBS dodge_harness
    LABELS unit)
endif()
if(TARGET dodge-replay)
  dodge_add_catch_test(NAME test_closed_loop
    SOURCES test_closed_loop.cpp test_structure_closed_loop.cpp
    LIBS dodge_harness dodge_params
    LABELS unit slow)
  target_compile_definitions(test_closed_loop PRIVATE DODGE_REPLAY_EXE="$<TARGET_FILE:dodge-replay>")
  add_dependencies(test_closed_loop dodge-replay)
endif()
