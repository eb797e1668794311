# The lab of lab_two_walkers.yaml furnished: two tables (0.75 m high, 1.6 x 0.8 m), a shelf
# (0.4 x 2.0 x 2.0 m, turned 30 deg), a wide cabinet (0.6 x 2.0 x 1.0 m) across the straight
# path, and one person walking back and forth between them. The straight path at 1.2 m clears
# the first table by 0.45 m (the MAV's radius is 0.4 m) and meets the cabinet, which the MAV
# must pass over (1.4 m and up) or round (1.6 m between it and the second table).
name: furniture
duration_s: 25
world: {bounds_min: [-1.0, -4.0, 0.0], bounds_max: [9.0, 4.0, 3.0]}
mav: {start: [0.0, 0.0, 1.2], start_yaw_deg: 0, goal: [8.0, 0.0, 1.2], max_speed_mps: 1.5}
static_obstacles:
  - {type: box, center: [2.2, 0.3, 0.375], size: [1.6, 0.8, 0.75], yaw_deg: 20}   # table under the path
  - {type: box, center: [5.0, -2.5, 0.375], size: [1.6, 0.8, 0.75], yaw_deg: 0}   # table to the right
  - {type: box, center: [4.0, 2.2, 1.0], size: [0.4, 2.0, 2.0], yaw_deg: 30}      # shelf to the left
  - {type: box, center: [6.0, 0.5, 0.5], size: [0.6, 2.0, 1.0], yaw_deg: 0}       # cabinet across the path
walkers:
  # Between the first table and the second, from the right wall to the shelf and back.
  - waypoints: [[3.6, -3.2, 0.9], [3.6, 0.6, 0.9]]
    speed_mps: 1.0
    loop: true
    start_delay_s: 1.0
disturbance: {accel_sigma_mps2: [0.3, 0.3, 0.1], correlation_time_s: 0.5}
