# dodge_port_host: the laptop's adapters — depth sequences on disk (dodge's replay layout and
# TUM RGB-D), CSV pose tracks, atomic CSV logs, progress lines. The top level adds sim/, params/, world/ and
# png16/ itself (they build on the Jetson too); this file must not.
add_library(dodge_port_host STATIC
  dodge/port/atomic_file.cpp
  dodge/port/csv_writer.cpp
  dodge/port/progress_line.cpp
  dodge/port/csv_reader.cpp
  dodge/port/camera_config.cpp
  dodge/port/pose_track.cpp
  dodge/port/depth_sequence.cpp
  dodge/port/state_from_poses.cpp
)
target_include_directories(dodge_port_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dodge_port_host PUBLIC dodge::core dodge_params dodge_png16)
target_compile_options(dodge_port_host PRIVATE -Wall -Wextra -Wpedantic -Werror)
