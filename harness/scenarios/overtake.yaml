# A slow walker ahead on the MAV's path, going the same way: the MAV has to pass them.
name: overtake
duration_s: 25
world: {bounds_min: [-1.0, -3.0, 0.0], bounds_max: [13.0, 3.0, 3.0]}
mav: {start: [0.0, 0.0, 1.2], goal: [12.0, 0.0, 1.2], max_speed_mps: 1.5}
walkers:
  - waypoints: [[2.5, 0.0, 0.9], [13.0, 0.0, 0.9]]
    speed_mps: 0.5
    loop: false
