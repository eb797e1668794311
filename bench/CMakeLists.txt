# dodge-bench: one Google Benchmark program gathering every component benchmark. Each component
# adds its own file components/bm_<component>.cpp (BM_Detect, BM_TrackerUpdate, BM_QpSolve,
# BM_MpcStep, BM_MpcFeedback, BM_PipelineFrame, BM_StaticMapUpdate).
find_package(benchmark REQUIRED)

file(GLOB DODGE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/components/bm_*.cpp)
if(DODGE_BENCH_SOURCES)
  add_executable(dodge-bench ${DODGE_BENCH_SOURCES})
  target_include_directories(dodge-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(dodge-bench PRIVATE dodge::core dodge_qp_mpc_like benchmark::benchmark benchmark::benchmark_main)
  if(TARGET dodge_sim)
    target_link_libraries(dodge-bench PRIVATE dodge_sim)
  endif()
  # Debian's arm64 Google Benchmark has no static library: the bench programs alone link it
  # dynamically on the Jetson build.
endif()

# Further programs, as their issues land.
add_optional_subdirectory(qp_bench)       # dodge-qp-bench (QP issue)
add_optional_subdirectory(budget)         # dodge-budget (budget issue)
add_optional_subdirectory(instructions)   # callgrind instruction counts (budget issue)
