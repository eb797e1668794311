# The chance-constrained MPC (issue 6): model discretisation, cost, constraints, condensing, RTI.
target_sources(dodge_core PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/mpc_params.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/discretization.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/chance_constraint.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/braking_constraint.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fov.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/static_constraint.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/uncertainty.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/stage_cost.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/yaw_reference.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/linearization.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/qp_layout.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/condensing.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/merit.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/line_search.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mpc_plan.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fallback.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/warm_start.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mpc_diagnostics.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mpc_input_validation.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/obstacle_stages.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mpc_qp_solver.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cc_mpc.cpp
)

# Which constraint families the MPC's QP has room for (mpc_dims.hpp). PUBLIC: every target that
# links the core sizes the MPC's arrays the same way.
option(DODGE_MPC_BRAKING_ROWS "The MPC's braking rows (braking_constraint.hpp): K rows a stage, K slacks" ON)
option(DODGE_MPC_FOV_ROWS "The MPC's FOV rows (fov.hpp): 5 rows a stage" ON)
option(DODGE_MPC_STATIC_FACES "The MPC's static faces (static_constraint.hpp): 6 rows a stage, 5 slacks" ON)
foreach(family DODGE_MPC_BRAKING_ROWS DODGE_MPC_FOV_ROWS DODGE_MPC_STATIC_FACES)
  if(${family})
    target_compile_definitions(dodge_core PUBLIC ${family}=1)
  else()
    target_compile_definitions(dodge_core PUBLIC ${family}=0)
  endif()
endforeach()
