# The lab with a wall across it at x = 4 m (two boxes from the side walls, floor to ceiling)
# leaving a door 1.2 m wide and 2.1 m high (a lintel box above it up to the ceiling). The door
# is 1.5 m to the left of the straight line start -> goal: the MAV must pass it, its centre
# within 0.2 m of the door's middle (radius 0.4 m), between 0.3 m and 1.7 m high.
name: doorway
duration_s: 30
world: {bounds_min: [-1.0, -4.0, 0.0], bounds_max: [9.0, 4.0, 3.0]}
mav: {start: [0.0, 0.0, 1.2], start_yaw_deg: 0, goal: [8.0, 0.0, 1.2], max_speed_mps: 1.5}
static_obstacles:
  # Right of the door: y from the right wall (-4) to 0.9.
  - {type: box, center: [4.0, -1.55, 1.5], size: [0.2, 4.9, 3.0], yaw_deg: 0}
  # Left of the door: y from 2.1 to the left wall (4).
  - {type: box, center: [4.0, 3.05, 1.5], size: [0.2, 1.9, 3.0], yaw_deg: 0}
  # The lintel: over the door (y 0.9 .. 2.1) from 2.1 m up to the ceiling.
  - {type: box, center: [4.0, 1.5, 2.55], size: [0.2, 1.2, 0.9], yaw_deg: 0}
disturbance: {accel_sigma_mps2: [0.3, 0.3, 0.1], correlation_time_s: 0.5}
