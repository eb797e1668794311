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
