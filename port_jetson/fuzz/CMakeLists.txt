# The libFuzzer targets of the Bebop link, as their own small project: they need clang's
# -fsanitize=fuzzer, the main build uses g++. run_fuzzer.sh configures and builds this from any
# checkout, then runs one target for a bounded time.
cmake_minimum_required(VERSION 3.25)
project(dodge_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(JETSON ${CMAKE_CURRENT_SOURCE_DIR}/..)
set(FLAGS -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
add_library(bebop_codec_fuzz STATIC
  ${JETSON}/bebop/frame.cpp
  ${JETSON}/bebop/commands.cpp
  ${JETSON}/bebop/discovery_json.cpp)
target_include_directories(bebop_codec_fuzz PUBLIC ${JETSON})
target_compile_options(bebop_codec_fuzz PRIVATE -g -O1 -fsanitize=fuzzer-no-link,address,undefined
                       -fno-sanitize-recover=undefined -Wall -Wextra -Werror)
foreach(name fuzz_frames fuzz_discovery)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE bebop_codec_fuzz)
  target_compile_options(${name} PRIVATE ${FLAGS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
