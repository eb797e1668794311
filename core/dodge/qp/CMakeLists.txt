# The dense active-set QP solver: header-only templates plus the status names.
target_sources(dodge_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/qp_status.cpp)
