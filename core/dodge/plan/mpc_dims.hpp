#pragma once
// The MPC's compile-time dimensions: the horizon and obstacle count of the build (capacity.hpp)
// and which constraint families it has. Every capacity of the MPC and of its condensed QP
// follows from them (max_qp_vars, max_qp_rows), so a family compiled out costs no rows, no
// slack and no memory, as HPIPM sizes its memory from d_dense_qp_dim.
//
// A family is chosen with a CMake option of core/dodge/plan/CMakeLists.txt, seen by every
// target that links the core: DODGE_MPC_BRAKING_ROWS (braking_constraint.hpp; K rows a stage
// and K slacks), DODGE_MPC_FOV_ROWS (fov.hpp; kNumFovPlanes rows a stage) and
// DODGE_MPC_STATIC_FACES (static_constraint.hpp; kMaxStaticFacesPerStage rows a stage and
// kMaxStaticSlacks slacks). A build without a family rejects parameters that enable it
// (validate_dims): the MPC then brakes, as with any invalid parameter; so a build without FOV
// rows or static faces needs mpc.fov.enabled or mpc.static_obstacles.enabled false.
//
// Rows per stage: K chance rows, kStateRowsPerStage state rows (4 horizontal speed rows of
// speed_polygon.hpp, 1 vertical speed row, up to 3 position rows of the altitude and workspace
// box), K braking rows, kNumFovPlanes FOV rows and up to kMaxStaticFacesPerStage static faces
// (static_constraint.hpp). Variables: 4 inputs a stage, then the slacks: K chance, 1 FOV,
// K braking, up to kMaxStaticSlacks static (qp_layout.hpp).
#include "dodge/capacity.hpp"

#ifndef DODGE_MPC_BRAKING_ROWS
#define DODGE_MPC_BRAKING_ROWS 1
#endif
#ifndef DODGE_MPC_FOV_ROWS
#define DODGE_MPC_FOV_ROWS 1
#endif
#ifndef DODGE_MPC_STATIC_FACES
#define DODGE_MPC_STATIC_FACES 1
#endif

namespace dodge::plan {

inline constexpr int kNumFovPlanes = 5;
inline constexpr int kStateRowsPerStage = 8;
inline constexpr int kMaxStaticFacesPerStage = 6;
// Static slacks: one per block of consecutive stages (qp_layout.hpp).
inline constexpr int kMaxStaticSlacks = 5;

struct MpcDims {
  int horizon = 0;                 // N at most
  int obstacles = 0;               // K at most
  int state_rows_per_stage = 0;
  int fov_planes_per_stage = 0;    // kNumFovPlanes with the FOV rows, else 0
  int static_faces_per_stage = 0;  // at most; 0 without the static faces
  bool braking_rows = false;       // K braking rows a stage and K braking slacks
};

inline constexpr MpcDims kMpcDims{kMaxHorizon,
                                  kMaxMpcObstacles,
                                  kStateRowsPerStage,
                                  DODGE_MPC_FOV_ROWS != 0 ? kNumFovPlanes : 0,
                                  DODGE_MPC_STATIC_FACES != 0 ? kMaxStaticFacesPerStage : 0,
                                  DODGE_MPC_BRAKING_ROWS != 0};

constexpr int max_braking_per_stage(const MpcDims& d) { return d.braking_rows ? d.obstacles : 0; }
// Slacks: K chance, 1 FOV, K braking, up to kMaxStaticSlacks static.
constexpr int max_slacks(const MpcDims& d) {
  return d.obstacles + 1 + max_braking_per_stage(d) +
         (d.static_faces_per_stage > 0 ? (d.horizon < kMaxStaticSlacks ? d.horizon : kMaxStaticSlacks) : 0);
}
constexpr int max_qp_vars(const MpcDims& d) { return d.horizon * kInputDim + max_slacks(d); }
constexpr int max_qp_rows(const MpcDims& d) {
  return d.horizon * (d.obstacles + d.state_rows_per_stage + max_braking_per_stage(d) +
                      d.fov_planes_per_stage + d.static_faces_per_stage);
}

inline constexpr int kMaxInputVars = kMaxHorizon * kInputDim;  // 100
// With every family: 22 slacks, 122 variables, 875 rows; without the braking rows 14, 114, 675;
// without the FOV rows 125 rows fewer; without the static faces 150 rows and 5 slacks fewer.
inline constexpr int kMaxSlacks = max_slacks(kMpcDims);
inline constexpr int kMaxQpVars = max_qp_vars(kMpcDims);
inline constexpr int kMaxQpRows = max_qp_rows(kMpcDims);

}  // namespace dodge::plan
