# dodge_sim: the synthetic depth renderer (pure C++17 + Eigen + core, no OpenCV), used by the
# detector's tests, the benchmarks and the closed-loop world (port_host/world), on the host and
# on the aarch64 build alike.
add_library(dodge_sim STATIC
  scene.cpp
  ray_intersect.cpp
  plane_raster.cpp
  object_raster.cpp
  pixel_random.cpp
  simd_kernel.cpp
  depth_noise.cpp
  depth_renderer.cpp
)
add_library(dodge::sim ALIAS dodge_sim)
target_include_directories(dodge_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dodge_sim PUBLIC dodge::core Eigen3::Eigen)
target_compile_options(dodge_sim PRIVATE -Wall -Wextra -Wpedantic -Werror)
# The ellipsoid rows' sqrt inlines as one instruction only without errno (it never sees a
# negative argument): then the loop vectorises. Results are unchanged (errno only).
set_source_files_properties(object_raster.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
