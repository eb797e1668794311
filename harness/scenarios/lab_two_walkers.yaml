# The paper's Scenario 1 (Sec. V): a confined lab, the MAV flies 8 m from start to goal while
# two people walk back and forth across its path at about 1.2 m/s.
name: lab_two_walkers
duration_s: 25
world: {bounds_min: [-1.0, -4.0, 0.0], bounds_max: [9.0, 4.0, 3.0]}
mav: {start: [0.0, 0.0, 1.2], start_yaw_deg: 0, goal: [8.0, 0.0, 1.2], max_speed_mps: 1.5}
walkers:
  # First person crosses 3 m in front of the start, reaching the straight path after 2.5 s.
  - waypoints: [[3.0, -3.0, 0.9], [3.0, 3.0, 0.9]]
    speed_mps: 1.2
    loop: true
  # Second person crosses the other way 2.5 m further on, a little later.
  - waypoints: [[5.5, 3.0, 0.9], [5.5, -3.0, 0.9]]
    speed_mps: 1.2
    loop: true
    start_delay_s: 1.5
disturbance: {accel_sigma_mps2: [0.3, 0.3, 0.1], correlation_time_s: 0.5}
