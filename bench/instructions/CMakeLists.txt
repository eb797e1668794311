# dodge-icount-qp: cold and warm QP solves between callgrind client requests, for
# count-instructions (README.md here). Host builds only: valgrind does not run under qemu.
include(CheckIncludeFileCXX)
check_include_file_cxx(valgrind/callgrind.h DODGE_HAVE_CALLGRIND_H)
if(DODGE_HAVE_CALLGRIND_H AND NOT CMAKE_CROSSCOMPILING)
  add_executable(dodge-icount-qp icount_qp.cpp)
  target_include_directories(dodge-icount-qp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_link_libraries(dodge-icount-qp PRIVATE dodge::core dodge_qp_mpc_like)
  target_compile_options(dodge-icount-qp PRIVATE -Wall -Wextra -Werror)
endif()
