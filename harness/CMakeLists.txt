# The laptop's programs: dodge-sim (closed loop) and dodge-replay (open loop from PNG
# sequences), on dodge_harness (run metrics, summaries, the closed-loop runner).
add_library(dodge_harness STATIC
  dodge/harness/run_metrics.cpp
  dodge/harness/summary.cpp
)
target_include_directories(dodge_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dodge_harness PUBLIC dodge::core dodge_world dodge_port_host)
target_compile_options(dodge_harness PRIVATE -Wall -Wextra -Wpedantic -Werror)
