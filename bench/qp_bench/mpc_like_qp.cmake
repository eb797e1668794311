# dodge_qp_mpc_like: the MPC-shaped QP generator (mpc_like_qp.hpp/.cpp), compiled once for the
# QP benchmarks and the QP tests. Included from bench/qp_bench and tests/qp (the sanitizer build
# has no bench/), so it is defined by whichever comes first.
if(NOT TARGET dodge_qp_mpc_like)
  add_library(dodge_qp_mpc_like STATIC ${CMAKE_CURRENT_LIST_DIR}/mpc_like_qp.cpp)
  target_include_directories(dodge_qp_mpc_like PUBLIC ${CMAKE_CURRENT_LIST_DIR})
  target_link_libraries(dodge_qp_mpc_like PUBLIC dodge::core)
endif()
