# One person crosses the MAV's path at right angles, timed to meet it halfway.
name: crossing
duration_s: 20
world: {bounds_min: [-1.0, -4.0, 0.0], bounds_max: [11.0, 4.0, 3.0]}
mav: {start: [0.0, 0.0, 1.2], goal: [10.0, 0.0, 1.2], max_speed_mps: 1.5}
walkers:
  - waypoints: [[5.0, -3.5, 0.9], [5.0, 3.5, 0.9]]
    speed_mps: 1.2
    loop: false
    start_delay_s: 1.0
