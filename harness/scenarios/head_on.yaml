# One person walks straight at the MAV along its path.
name: head_on
duration_s: 20
world: {bounds_min: [-1.0, -3.0, 0.0], bounds_max: [11.0, 3.0, 3.0]}
mav: {start: [0.0, 0.0, 1.2], goal: [10.0, 0.0, 1.2], max_speed_mps: 1.5}
walkers:
  - waypoints: [[10.0, 0.0, 0.9], [0.0, 0.0, 0.9]]
    speed_mps: 1.2
    loop: false
