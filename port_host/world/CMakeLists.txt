# dodge_world: the simulated world of the host harness — the 1 kHz plant, walkers, static
# obstacles, the separation measure, the estimator's noise and the scenario YAML. No OpenCV, so
# the Jetson cross build compiles and tests it too.
add_library(dodge_world STATIC
  dodge/world/plant.cpp
  dodge/world/separation.cpp
  dodge/world/walker.cpp
  dodge/world/estimator.cpp
  dodge/world/scenario.cpp
  dodge/world/world.cpp
)
target_include_directories(dodge_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dodge_world PUBLIC dodge::core dodge_params)
target_compile_options(dodge_world PRIVATE -Wall -Wextra -Wpedantic -Werror)
