#pragma once
// Compile-time capacities of the core (docs/design.md "Static allocation"). Every buffer in core is
// sized from these; inputs beyond them are rejected with Status::InvalidInput or reported as
// Status::CapacityExceeded, never silently truncated.
#include <cstddef>

namespace dodge {

inline constexpr int kMaxImageWidth = 848;   // RealSense D435 depth at 60 Hz
inline constexpr int kMaxImageHeight = 480;
inline constexpr int kMaxImagePixels = kMaxImageWidth * kMaxImageHeight;
inline constexpr int kMaxDetections = 32;    // obstacles found in one depth frame
inline constexpr int kMaxTracks = 32;        // obstacles tracked at once
inline constexpr int kMaxMpcObstacles = 8;   // obstacles fed to the MPC (paper: 2)
inline constexpr int kMaxHorizon = 25;       // MPC stages N (paper: 25 x 60 ms = 1.5 s)
// Static boxes (static_obstacle.hpp) handed to the MPC in one step: the static map's cells and
// static tracks near the MAV, nearest first.
inline constexpr int kMaxStaticBoxes = 256;

inline constexpr int kStateDim = 9;          // x = [px py pz vx vy vz phi theta psi]
inline constexpr int kInputDim = 4;          // u = [phi_c theta_c vz_c psi_rate_c]

}  // namespace dodge
