include(${CMAKE_CURRENT_SOURCE_DIR}/mpc_like_qp.cmake)

# dodge-qp-bench: solves a directory of .qp files (the Maros–Meszaros format) and reports.
add_executable(dodge-qp-bench qp_bench_main.cpp qp_file.cpp)
target_include_directories(dodge-qp-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dodge-qp-bench PRIVATE dodge::core)
target_compile_options(dodge-qp-bench PRIVATE -Wall -Wextra -Werror)
dodge_static_link(dodge-qp-bench)

# dodge-qp-mpc-sequence: BM_QpSolve's MPC-shaped sequence as a plain program, for callgrind.
add_executable(dodge-qp-mpc-sequence qp_mpc_sequence_main.cpp)
target_include_directories(dodge-qp-mpc-sequence PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dodge-qp-mpc-sequence PRIVATE dodge::core dodge_qp_mpc_like)
target_compile_options(dodge-qp-mpc-sequence PRIVATE -Wall -Wextra -Werror)
