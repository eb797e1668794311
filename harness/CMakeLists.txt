# The laptop's programs: dodge-sim (closed loop) and dodge-replay (open loop from PNG
# sequences), on dodge_harness (run metrics, summaries, scene, logs, the closed-loop runner).
find_package(Threads REQUIRED)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/opencv_modules.cmake)
add_library(dodge_harness STATIC
  dodge/harness/run_metrics.cpp
  dodge/harness/summary.cpp
  dodge/harness/sim_scene.cpp
  dodge/harness/truth_table.cpp
)
target_include_directories(dodge_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dodge_harness PUBLIC dodge::core dodge_world dodge_port_host dodge_sim
  Threads::Threads dodge::opencv)
target_compile_options(dodge_harness PRIVATE -Wall -Wextra -Wpedantic -Werror)

# The closed loop, the replay and their programs drive dodge::Pipeline (core/dodge/pipeline).
if(DODGE_HAVE_PIPELINE)
  target_sources(dodge_harness PRIVATE
    dodge/harness/run_logs.cpp
    dodge/harness/static_map_log.cpp
    dodge/harness/closed_loop.cpp
    dodge/harness/batch.cpp
    dodge/harness/replay_viz.cpp
  )
  # dodge-sim finds harness/report.py in the source tree it was built from.
  add_executable(dodge-sim tools/dodge_sim.cpp)
  target_link_libraries(dodge-sim PRIVATE dodge_harness)
  target_compile_definitions(dodge-sim PRIVATE DODGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(dodge-sim PRIVATE -Wall -Wextra -Werror)

  add_executable(dodge-replay tools/dodge_replay.cpp)
  target_link_libraries(dodge-replay PRIVATE dodge_harness)
  target_compile_options(dodge-replay PRIVATE -Wall -Wextra -Werror)
endif()
