# A corridor 2.4 m wide with a right-angle turn to the left, built from wall boxes (0.2 m thick,
# floor to ceiling) inside a bigger room: the first leg along x (x 0 .. 10, y -1.2 .. 1.2), the
# second along y (x 7.6 .. 10, y -1.2 .. 10), open at its end into the room. The goal is in the
# second leg, out of sight of the start behind the inner corner.
name: l_corridor
duration_s: 35
world: {bounds_min: [-1.0, -2.0, 0.0], bounds_max: [11.0, 11.0, 3.0]}
mav: {start: [1.0, 0.0, 1.2], start_yaw_deg: 0, goal: [8.8, 8.5, 1.2], max_speed_mps: 1.5}
static_obstacles:
  # The first leg's right wall and the wall behind the start.
  - {type: box, center: [5.0, -1.3, 1.5], size: [10.4, 0.2, 3.0], yaw_deg: 0}
  - {type: box, center: [-0.1, 0.0, 1.5], size: [0.2, 2.4, 3.0], yaw_deg: 0}
  # The outer wall of the turn and of the second leg.
  - {type: box, center: [10.1, 4.3, 1.5], size: [0.2, 11.4, 3.0], yaw_deg: 0}
  # The inner corner: the first leg's left wall and the second leg's left wall.
  - {type: box, center: [3.7, 1.3, 1.5], size: [7.8, 0.2, 3.0], yaw_deg: 0}
  - {type: box, center: [7.5, 5.6, 1.5], size: [0.2, 8.8, 3.0], yaw_deg: 0}
disturbance: {accel_sigma_mps2: [0.3, 0.3, 0.1], correlation_time_s: 0.5}
