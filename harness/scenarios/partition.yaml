# The lab of lab_two_walkers.yaml with a free-standing partition (a screen 3 m wide and 2.4 m
# high) across the straight flight path, halfway: the MAV must see it in the depth images and go
# round it (1.5 m free on either side between the partition and the 4 m of room to each wall).
# No walkers: the only thing to avoid is structure.
name: partition
duration_s: 25
world: {bounds_min: [-1.0, -4.0, 0.0], bounds_max: [9.0, 4.0, 3.0]}
mav: {start: [0.0, 0.0, 1.2], start_yaw_deg: 0, goal: [8.0, 0.0, 1.2], max_speed_mps: 1.5}
static_obstacles:
  - {type: box, center: [4.0, 0.0, 1.2], size: [0.2, 3.0, 2.4], yaw_deg: 0}
disturbance: {accel_sigma_mps2: [0.3, 0.3, 0.1], correlation_time_s: 0.5}
