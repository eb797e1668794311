# The core pipeline (issue 6): detector + tracker + MPC behind on_depth / on_control.
target_sources(dodge_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/pipeline.cpp)
