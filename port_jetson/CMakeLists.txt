# port_jetson: the Bebop link, the RealSense source, pose input and the onboard executive.
# Threads, clocks and POSIX sockets are allowed here (not in core).
find_package(Threads REQUIRED)

set(DODGE_JETSON_WARNINGS -Wall -Wextra -Wpedantic -Werror)

# The drone's protocol over POSIX sockets, and the socket helpers.
add_library(dodge_bebop STATIC
  net/socket.cpp
  bebop/frame.cpp
  bebop/commands.cpp
  bebop/discovery_json.cpp
  bebop/ack_buffers.cpp
  bebop/piloting_command.cpp
  bebop/link.cpp
)
target_include_directories(dodge_bebop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dodge_bebop PUBLIC dodge::core Threads::Threads)
target_compile_options(dodge_bebop PRIVATE ${DODGE_JETSON_WARNINGS})

# The drone's side, for tests and bench dry runs.
add_library(dodge_fake_bebop STATIC fake_drone/fake_bebop.cpp)
target_link_libraries(dodge_fake_bebop PUBLIC dodge_bebop)
target_compile_options(dodge_fake_bebop PRIVATE ${DODGE_JETSON_WARNINGS})

# Pose input, RealSense bookkeeping (SDK-free), safety policy, binary log, the executive.
add_library(dodge_onboard STATIC
  pose/pose_message.cpp
  pose/pose_receiver.cpp
  realsense/depth_bookkeeping.cpp
  safety/safety_policy.cpp
  log/binary_log.cpp
  executive/onboard_executive.cpp
)
target_link_libraries(dodge_onboard PUBLIC dodge_bebop)
target_compile_options(dodge_onboard PRIVATE ${DODGE_JETSON_WARNINGS})

# The RealSense adapter itself, only where the SDK is installed (not on this build machine).
find_package(realsense2 QUIET)
if(realsense2_FOUND)
  target_sources(dodge_onboard PRIVATE realsense/realsense_source.cpp)
  target_link_libraries(dodge_onboard PUBLIC realsense2::realsense2)
  target_compile_definitions(dodge_onboard PUBLIC DODGE_HAVE_REALSENSE=1)
  message(STATUS "port_jetson: librealsense2 found, the RealSense source is built")
else()
  message(STATUS "port_jetson: librealsense2 not found, dodge-onboard is built without the camera (replay only)")
endif()

# The replay source reads the harness's sequence layout through dodge_port_host (no OpenCV).
if(TARGET dodge_port_host)
  add_library(dodge_onboard_replay STATIC source/replay_source.cpp)
  target_link_libraries(dodge_onboard_replay PUBLIC dodge_onboard dodge_port_host)
  target_compile_definitions(dodge_onboard_replay PUBLIC DODGE_HAVE_REPLAY=1)
  target_compile_options(dodge_onboard_replay PRIVATE ${DODGE_JETSON_WARNINGS})
endif()

# The onboard section of the parameter file (yaml-cpp through dodge_params).
add_library(dodge_onboard_config STATIC config/onboard_config.cpp)
target_link_libraries(dodge_onboard_config PUBLIC dodge_onboard dodge_params)
target_compile_options(dodge_onboard_config PRIVATE ${DODGE_JETSON_WARNINGS})

# The onboard section's keys as Markdown, for port_jetson/README.md (tests/jetson checks it).
add_executable(dodge-onboard-params-doc tools/dodge_onboard_params_doc.cpp)
target_link_libraries(dodge-onboard-params-doc PRIVATE dodge_onboard_config)
target_compile_options(dodge-onboard-params-doc PRIVATE ${DODGE_JETSON_WARNINGS})

# The fake drone as a program, for bench dry runs.
add_executable(dodge-fake-bebop tools/dodge_fake_bebop.cpp)
target_link_libraries(dodge-fake-bebop PRIVATE dodge_fake_bebop)
target_compile_options(dodge-fake-bebop PRIVATE ${DODGE_JETSON_WARNINGS})
dodge_static_link(dodge-fake-bebop)

# The executive needs the core pipeline (core/dodge/pipeline).
if(EXISTS ${PROJECT_SOURCE_DIR}/core/dodge/pipeline/pipeline.hpp)
  add_library(dodge_onboard_pipeline STATIC executive/pipeline_planner.cpp)
  target_link_libraries(dodge_onboard_pipeline PUBLIC dodge_onboard)
  target_compile_options(dodge_onboard_pipeline PRIVATE ${DODGE_JETSON_WARNINGS})

  add_executable(dodge-onboard tools/dodge_onboard.cpp)
  target_link_libraries(dodge-onboard PRIVATE dodge_onboard_pipeline dodge_onboard_config
                        $<TARGET_NAME_IF_EXISTS:dodge_onboard_replay>)
  target_compile_options(dodge-onboard PRIVATE ${DODGE_JETSON_WARNINGS})
  dodge_static_link(dodge-onboard)
else()
  message(STATUS "port_jetson: core/dodge/pipeline not there yet, dodge-onboard is not built")
endif()

# Binary log -> replay layout (a laptop tool: needs dodge_port_host).
if(TARGET dodge_port_host)
  add_executable(dodge-log-export tools/dodge_log_export.cpp)
  target_link_libraries(dodge-log-export PRIVATE dodge_onboard dodge_port_host)
  target_compile_options(dodge-log-export PRIVATE ${DODGE_JETSON_WARNINGS})
  dodge_static_link(dodge-log-export)
endif()

